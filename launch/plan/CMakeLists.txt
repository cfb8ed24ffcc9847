sigtrack_add_module_part(launch plan SOURCES src/launch_plan.cpp
  DEPS sigtrack::config PRIVATE_DEPS fmt::fmt)

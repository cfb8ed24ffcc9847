sigtrack_add_module_part(launch remote SOURCES src/node_command.cpp
  DEPS sigtrack::launch_plan PRIVATE_DEPS fmt::fmt)

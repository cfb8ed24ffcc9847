sigtrack_add_module_part(launch supervisor SOURCES src/supervisor.cpp
  DEPS spdlog::spdlog PRIVATE_DEPS fmt::fmt Threads::Threads)

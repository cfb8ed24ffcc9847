# The node runtime and the common command line of every executable.
sigtrack_add_area(node
  SOURCES node_runtime.cpp node_main.cpp
  DEPS sigtrack::transport sigtrack::clock sigtrack::config CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(sigtrack_node PRIVATE
  SIGTRACK_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

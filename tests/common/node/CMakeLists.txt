sigtrack_add_test(test_node_runtime SOURCES test_node_runtime.cpp DEPS sigtrack::node sigtrack::config
  LABELS unit TIMEOUT 120)

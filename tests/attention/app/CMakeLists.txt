# The sig-attention executable as a child process: batch mode end to end, --help, bad config.
sigtrack_add_test(test_sig_attention SOURCES test_sig_attention.cpp
  DEPS sigtrack::eventlog sigtrack::proto nlohmann_json::nlohmann_json Boost::headers
  LABELS integration TIMEOUT 120)
if(TARGET sig-attention)
  add_dependencies(test_sig_attention sig-attention)
endif()
sigtrack_add_test(test_sig_attention_node SOURCES test_node_mode.cpp
  DEPS sigtrack::node sigtrack::config Boost::headers LABELS integration TIMEOUT 120)
if(TARGET sig-attention)
  add_dependencies(test_sig_attention_node sig-attention)
endif()

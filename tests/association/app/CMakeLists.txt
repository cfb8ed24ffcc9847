# sig-association as a program: batch mode on a rendered scene, --help, configuration errors.
sigtrack_add_test(test_sig_association SOURCES test_sig_association.cpp
  DEPS sigtrack::association_engine sigtrack::sim_score sigtrack::sim_truth sigtrack::eventlog
       OpenSSL::Crypto Boost::boost
  LABELS integration TIMEOUT 300)
add_dependencies(test_sig_association sig-scene sig-association)
sigtrack_add_test(test_sig_association_node SOURCES test_node_mode.cpp
  DEPS sigtrack::node sigtrack::config Boost::headers LABELS integration TIMEOUT 120)
add_dependencies(test_sig_association_node sig-association)

# Tests that run our executables as separate processes.
sigtrack_add_test(test_two_process_transport SOURCES test_two_process_transport.cpp
  DEPS Boost::boost Threads::Threads LABELS integration TIMEOUT 300)
add_dependencies(test_two_process_transport sig-probe)
sigtrack_add_test(test_bag SOURCES test_bag.cpp DEPS sigtrack::eventlog sigtrack::wire Boost::boost
  LABELS integration TIMEOUT 300)
add_dependencies(test_bag sig-bag sig-probe)

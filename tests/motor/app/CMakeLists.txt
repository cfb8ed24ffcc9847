# The sig-motor executable: batch mode, config errors, and node mode over loopback TCP with test
# peers named "attention" and "face".
sigtrack_add_test(test_sig_motor SOURCES test_sig_motor.cpp
  DEPS sigtrack::node sigtrack::eventlog sigtrack::config LABELS integration TIMEOUT 120)
if(TARGET sig-motor)
  add_dependencies(test_sig_motor sig-motor)
endif()

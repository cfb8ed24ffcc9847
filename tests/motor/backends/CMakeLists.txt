sigtrack_add_test(test_motor_sysfs SOURCES test_sysfs.cpp DEPS sigtrack::motor_backends
  LABELS unit TIMEOUT 30)
sigtrack_add_test(test_motor_replay SOURCES test_replay.cpp DEPS sigtrack::motor_backends
  LABELS unit TIMEOUT 30)

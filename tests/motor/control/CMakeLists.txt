sigtrack_add_test(test_motor_profile SOURCES test_profile.cpp DEPS sigtrack::motor_control
  LABELS unit TIMEOUT 30)
sigtrack_add_test(test_motor_controller SOURCES test_controller.cpp DEPS sigtrack::motor_control
  LABELS unit TIMEOUT 30)
sigtrack_add_test(test_motor_command_gate SOURCES test_command_gate.cpp
  DEPS sigtrack::motor_control LABELS unit TIMEOUT 30)
sigtrack_add_test(test_motor_velocity_estimator SOURCES test_velocity_estimator.cpp
  DEPS sigtrack::motor_control LABELS unit TIMEOUT 30)

sigtrack_add_test(test_motor_dc_motor SOURCES test_dc_motor.cpp DEPS sigtrack::motor_plant
  LABELS unit TIMEOUT 30)
# Closed loop: the shipped controller settings on the shipped simulated body.
sigtrack_add_test(test_motor_step_response SOURCES test_step_response.cpp
  DEPS sigtrack::motor_control sigtrack::motor_backends LABELS unit TIMEOUT 60)

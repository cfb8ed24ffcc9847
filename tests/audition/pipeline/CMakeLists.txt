sigtrack_add_test(test_motor_noise_canceller SOURCES test_motor_noise_canceller.cpp
  DEPS sigtrack::audition_pipeline LABELS unit)
sigtrack_add_test(test_motor_gate SOURCES test_motor_gate.cpp
  DEPS sigtrack::audition_pipeline LABELS unit)
sigtrack_add_test(test_audition_hold_back SOURCES test_hold_back.cpp
  DEPS sigtrack::audition_pipeline LABELS unit)
sigtrack_add_test(test_motor_noise_templates SOURCES test_motor_noise_templates.cpp
  DEPS sigtrack::audition_pipeline LABELS unit)

sigtrack_add_test(test_association_intake SOURCES test_event_intake.cpp test_body_yaw.cpp
  DEPS sigtrack::association_intake LABELS unit TIMEOUT 60)

sigtrack_add_test(test_sim_events SOURCES test_events.cpp test_event_config.cpp
  DEPS sigtrack::sim_events sigtrack::eventlog sigtrack::geometry LABELS unit TIMEOUT 30)
target_compile_definitions(test_sim_events PRIVATE SIGTRACK_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

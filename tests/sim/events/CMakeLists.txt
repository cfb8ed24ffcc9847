sigtrack_add_test(test_sim_events SOURCES test_events.cpp
  DEPS sigtrack::sim_events sigtrack::eventlog sigtrack::geometry LABELS unit TIMEOUT 30)

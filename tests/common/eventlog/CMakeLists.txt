# eventlog: see common/include/sigtrack/eventlog/
sigtrack_add_test(test_event_log
  SOURCES test_event_log.cpp test_event_log_damage.cpp
  DEPS sigtrack::eventlog
  LABELS unit TIMEOUT 60)

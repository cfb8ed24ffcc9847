sigtrack_add_test(test_clock_sync SOURCES test_clock_sync.cpp test_skewed_clock.cpp DEPS sigtrack::clock
  TIMEOUT 60)

sigtrack_add_test(test_association_engine SOURCES test_config.cpp test_engine.cpp
  DEPS sigtrack::association_engine LABELS unit TIMEOUT 60)

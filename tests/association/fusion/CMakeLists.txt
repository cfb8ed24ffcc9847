sigtrack_add_test(test_association_rules SOURCES test_association_rules.cpp test_snapshot.cpp
  DEPS sigtrack::association_engine LABELS unit TIMEOUT 60)

sigtrack_add_test(test_association_rules SOURCES test_association_rules.cpp test_snapshot.cpp
  DEPS sigtrack::association_engine LABELS unit TIMEOUT 60)
sigtrack_add_test(test_association_joining SOURCES test_joining.cpp
  DEPS sigtrack::association_engine sigtrack::sim_score LABELS unit TIMEOUT 60)
sigtrack_add_test(test_association_reidentify SOURCES test_reidentify.cpp
  DEPS sigtrack::association_engine LABELS unit TIMEOUT 60)

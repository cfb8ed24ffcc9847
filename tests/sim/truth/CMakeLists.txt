sigtrack_add_test(test_sim_truth SOURCES test_truth.cpp test_bundled_truth.cpp
  DEPS sigtrack::sim_truth sigtrack::geometry LABELS unit TIMEOUT 30)
target_compile_definitions(test_sim_truth PRIVATE SIGTRACK_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

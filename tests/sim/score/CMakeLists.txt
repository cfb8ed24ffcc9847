sigtrack_add_test(test_sim_score SOURCES test_score.cpp test_adapters.cpp
  DEPS sigtrack::sim_score sigtrack::eventlog nlohmann_json::nlohmann_json LABELS unit TIMEOUT 30)
# The CLI test runs the real executable.
add_dependencies(test_sim_score sig-score)

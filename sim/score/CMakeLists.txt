# The tracking scorer (issue 3, "Scoring"): CLEAR MOT, IDF1, coverage, azimuth error.
sigtrack_add_module_part(sim score SOURCES score.cpp adapters.cpp
  DEPS sigtrack::sim_truth sigtrack::eventlog sigtrack::proto
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt)
sigtrack_add_executable(sig-score SOURCES tool/main.cpp
  DEPS sigtrack::sim_score sigtrack::node sigtrack::eventlog)

sigtrack_add_test(test_attention_timeline SOURCES test_focus_timeline.cpp
  DEPS sigtrack::attention_timeline nlohmann_json::nlohmann_json LABELS unit TIMEOUT 60)

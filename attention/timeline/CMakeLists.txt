# The focus over time: motor commands in, segments (who was attended, from when, by which rule) out.
sigtrack_add_module_part(attention timeline
  SOURCES src/focus_timeline.cpp
  DEPS sigtrack::attention_focus sigtrack::proto
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt)

# Streams per type from world-frame observations (paper 2 §3.5, "Stream Formation").
sigtrack_add_module_part(association formation
  SOURCES src/stream.cpp src/stream_formation.cpp)

sigtrack_add_test(test_geometry SOURCES test_geometry.cpp DEPS sigtrack::geometry LABELS unit
  TIMEOUT 30)

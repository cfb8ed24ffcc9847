sigtrack_add_test(test_association_formation SOURCES test_stream_formation.cpp test_front_back.cpp
  DEPS sigtrack::association_formation LABELS unit TIMEOUT 60)

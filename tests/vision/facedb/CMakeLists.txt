# Tests of vision/facedb: the database file, its atomic writes and its damage reports.
sigtrack_add_vision_test(test_vision_face_database SOURCES test_face_database.cpp
  DEPS sigtrack::vision_facedb Threads::Threads Boost::headers LABELS unit TIMEOUT 60)

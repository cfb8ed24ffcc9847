# The face database file (an I/O part): versioned, CRC-32 checked, written atomically.
sigtrack_add_module_part(vision facedb
  SOURCES src/face_database.cpp
  DEPS opencv_core
  PRIVATE_DEPS Boost::headers)

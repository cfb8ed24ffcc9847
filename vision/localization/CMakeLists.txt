# Face localization: the pinhole model (common geometry) or paper Eq. (4); the intrinsics file
# reader is its only file I/O.
sigtrack_add_module_part(vision localization
  SOURCES src/face_localizer.cpp
  DEPS sigtrack::config sigtrack::geometry opencv_core opencv_calib3d)

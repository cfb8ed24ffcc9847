# Rectified pair in, masked disparity map out (paper 2 §3.4: area correlation; StereoBM or
# StereoSGBM by config).
sigtrack_add_module_part(stereo disparity
  SOURCES src/disparity.cpp
  DEPS sigtrack::config ${SIGTRACK_STEREO_OPENCV}
  PRIVATE_DEPS fmt::fmt)

# Chessboard calibration (cv::stereoCalibrate, cv::stereoRectify), the calibration file
# (cv::FileStorage YAML), rectification maps, and paper 2's affine alignment as the fallback.
sigtrack_add_module_part(stereo calibration
  SOURCES src/calibration.cpp
  DEPS sigtrack::config sigtrack::geometry ${SIGTRACK_STEREO_OPENCV}
  PRIVATE_DEPS fmt::fmt)

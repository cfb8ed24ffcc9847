# Chessboard calibration on opencv-doc's pairs, the calibration file, the affine fallback.
find_package(ZLIB REQUIRED)
sigtrack_add_test(test_stereo_calibration SOURCES test_calibration.cpp
  DEPS sigtrack::stereo_calibration opencv_imgcodecs opencv_imgproc opencv_calib3d ZLIB::ZLIB
       fmt::fmt
  LABELS unit TIMEOUT 120)

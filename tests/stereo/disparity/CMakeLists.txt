# The disparity map: aloe against its ground truth (opencv-doc), hand-made pairs, bad input.
find_package(ZLIB REQUIRED)
sigtrack_add_test(test_stereo_disparity SOURCES test_disparity.cpp
  DEPS sigtrack::stereo_disparity opencv_imgcodecs opencv_imgproc ZLIB::ZLIB fmt::fmt LABELS unit TIMEOUT 120)
target_compile_definitions(test_stereo_disparity PRIVATE
  SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

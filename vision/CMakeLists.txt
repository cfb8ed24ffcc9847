# vision/: the Vision module, sig-face (issue 5; paper 1 §4.2, paper 2 §3.2).
# Each part is a static library sigtrack_vision_<part> (alias sigtrack::vision_<part>) with its
# headers under vision/<part>/include/sigtrack/vision/; sigtrack::vision is all of them.
#   core            the types the parts hand each other (header only)
#   detection       YuNet (cv::dnn) or Haar/LBP cascades, box filters, skin-colour check
#   localization    pinhole model (intrinsics file or nominal field of view) and paper Eq. (4)
#   identification  aligned crops, Online LDA (incremental PCA + LDA), P_v of Eq. (4)/(5)
#   facedb          the enrolled people's file (versioned, checksummed, written atomically)
#   pipeline        the config, frames in -> face events out, database changes applied online
#   app             the sig-face executable
# OpenCV's objdetect/dnn/calib3d come with libopencv-dev (scripts/setup.sh); the face cascades
# with opencv-data; OpenCV's own face recognizers (contrib, for comparison in the tests) with
# libopencv-contrib-dev.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect dnn calib3d)
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

sigtrack_add_module(vision PARTS detection localization identification facedb pipeline CORE_DEPS sigtrack::config opencv_core)

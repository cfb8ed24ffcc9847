# Tests of sig-face as a program (vision/app) and of its live-camera source backend
# (common/src/sources/opencv_camera_source.cpp): the database tool, batch mode on a simulated
# scene against its truth, bad input, enrolment while the node runs.
sigtrack_add_vision_test(test_vision_camera_source SOURCES test_camera_source.cpp
  DEPS sigtrack::video_sources sigtrack::clock LABELS unit TIMEOUT 60)
sigtrack_add_vision_test(test_vision_sig_face SOURCES test_sig_face.cpp
  DEPS sigtrack::eventlog sigtrack::sim_scene sigtrack::sim_truth sigtrack::sim_video
       sigtrack::geometry OpenSSL::Crypto Boost::boost opencv_imgcodecs opencv_imgproc
  LABELS integration TIMEOUT 600)
add_dependencies(test_vision_sig_face sig-face sig-scene sig-bag)

# Tests of vision/detection: real faces (ORL images 6-10) in made-up frames, the YuNet model of
# ../shared/models and the cascades of opencv-data.
sigtrack_add_vision_test(test_vision_detection SOURCES test_detection.cpp
  DEPS sigtrack::vision_detection sigtrack::sim_scene opencv_imgcodecs LABELS unit TIMEOUT 120)

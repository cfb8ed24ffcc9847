# Tests of vision/pipeline: the shipped config, real faces in frames to face events, database
# changes applied online.
sigtrack_add_vision_test(test_vision_pipeline SOURCES test_pipeline.cpp
  DEPS sigtrack::vision_pipeline sigtrack::sim_scene opencv_imgcodecs LABELS unit TIMEOUT 120)
sigtrack_add_vision_test(test_vision_capture_config SOURCES test_capture_config.cpp
  DEPS sigtrack::vision_pipeline sigtrack::sim_scene LABELS unit TIMEOUT 60)

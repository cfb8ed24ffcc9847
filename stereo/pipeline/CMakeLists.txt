# Frame pairs in, StereoFrame events out: rectification, disparity, lengthwise objects.
sigtrack_add_module_part(stereo pipeline
  SOURCES src/stereo_pipeline.cpp
  DEPS sigtrack::stereo_calibration sigtrack::stereo_disparity sigtrack::stereo_objects
       sigtrack::video_sources sigtrack::config sigtrack::clock sigtrack::proto
  PRIVATE_DEPS fmt::fmt)

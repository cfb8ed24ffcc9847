# Radar chart, stream chart and status strip: pure drawing on cv::Mat.
sigtrack_add_module_part(viewer render
  SOURCES src/radar_chart.cpp src/stream_chart.cpp src/status_strip.cpp
  DEPS sigtrack::viewer_model opencv_core opencv_imgproc
  PRIVATE_DEPS fmt::fmt)

sigtrack_add_test(test_viewer_radar SOURCES test_radar.cpp
  DEPS sigtrack::viewer_render LABELS unit TIMEOUT 30)
sigtrack_add_test(test_viewer_stream_chart SOURCES test_stream_chart.cpp
  DEPS sigtrack::viewer_render LABELS unit TIMEOUT 30)

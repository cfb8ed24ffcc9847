sigtrack_add_test(test_viewer_model SOURCES test_viewer_model.cpp
  DEPS sigtrack::viewer_model LABELS unit TIMEOUT 30)
sigtrack_add_test(test_viewer_config SOURCES test_viewer_config.cpp
  DEPS sigtrack::viewer_model LABELS unit TIMEOUT 30)

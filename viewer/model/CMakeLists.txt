# The view state accumulated from events, and config/viewer.yaml's reader.
sigtrack_add_module_part(viewer model
  SOURCES src/viewer_model.cpp src/viewer_config_loader.cpp
  DEPS sigtrack::proto sigtrack::clock sigtrack::config)

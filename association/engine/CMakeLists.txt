# The parts wired together on proto events, and the settings from config/association.yaml.
sigtrack_add_module_part(association engine
  SOURCES src/association_engine.cpp src/association_config.cpp
  DEPS sigtrack::association_intake sigtrack::association_formation sigtrack::association_fusion
       sigtrack::config sigtrack::proto)

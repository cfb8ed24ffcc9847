sigtrack_add_executable(sig-scene SOURCES scene/main.cpp
  DEPS sigtrack::sim_render sigtrack::sim_events sigtrack::sim_video sigtrack::node sigtrack::eventlog PkgConfig::SNDFILE)

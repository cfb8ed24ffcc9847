sigtrack_add_executable(sig-scene SOURCES scene/main.cpp
  DEPS sigtrack::sim_render sigtrack::node sigtrack::eventlog PkgConfig::SNDFILE)

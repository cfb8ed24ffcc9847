sigtrack_add_executable(sig-speaker SOURCES main.cpp
  DEPS sigtrack::speaker sigtrack::node sigtrack::eventlog sigtrack::sources sigtrack::sim_live
       PkgConfig::SNDFILE)

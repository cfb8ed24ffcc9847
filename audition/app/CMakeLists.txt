sigtrack_add_executable(sig-sound SOURCES main.cpp
  DEPS sigtrack::audition sigtrack::node sigtrack::eventlog sigtrack::sources sigtrack::sim_live
       PkgConfig::SNDFILE)

sigtrack_add_executable(sig-stereo SOURCES main.cpp
  DEPS sigtrack::stereo sigtrack::node sigtrack::eventlog sigtrack::sources sigtrack::sim_live
       fmt::fmt)

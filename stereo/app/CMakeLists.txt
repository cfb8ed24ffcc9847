sigtrack_add_executable(sig-stereo SOURCES main.cpp
  DEPS sigtrack::stereo sigtrack::node sigtrack::eventlog sigtrack::video_sources sigtrack::sim_live_video
       fmt::fmt)

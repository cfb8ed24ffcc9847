sigtrack_add_executable(sig-face SOURCES main.cpp
  DEPS sigtrack::vision sigtrack::node sigtrack::eventlog sigtrack::video_sources sigtrack::sim_live_video
       sigtrack::sim_scene opencv_imgcodecs fmt::fmt)

sigtrack_add_executable(sig-face SOURCES main.cpp
  DEPS sigtrack::vision sigtrack::node sigtrack::eventlog sigtrack::sources sigtrack::sim_live
       sigtrack::sim_scene opencv_imgcodecs fmt::fmt)

# Camera and stereo video of a scene (issue 3): room, people with ORL faces, occluders, lighting;
# the stereo pair and its ground-truth disparity; MJPG .avi files with frame-time sidecars.
sigtrack_add_module_part(sim video SOURCES src/video.cpp
  DEPS sigtrack::sim_scene ${OpenCV_LIBS}
  PRIVATE_DEPS yaml-cpp)

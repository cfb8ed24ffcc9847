# The simulator as a live source (issue 3, "Modes: Live"): sim:SCENE.yaml audio, camera and stereo
# inputs that follow one scene clock and take the body yaw from motor state events (closed loop).
# Audio (sigtrack::sim_live) and video (sigtrack::sim_live_video) apart: the audio nodes do not
# link OpenCV.
sigtrack_add_module_part(sim live SOURCES src/body_yaw_feed.cpp src/live_audio_source.cpp
  DEPS sigtrack::sim_render sigtrack::sim_scene sigtrack::sources sigtrack::clock sigtrack::proto
  PRIVATE_DEPS sigtrack::geometry)
sigtrack_add_module_part(sim live_video SOURCES src/live_sources.cpp
  DEPS sigtrack::sim_live sigtrack::sim_video sigtrack::video_sources)

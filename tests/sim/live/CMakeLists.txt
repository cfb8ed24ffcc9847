# The simulator as a live source (sim/live): the body-yaw feed, the streaming audio against the
# offline renderer, a turn of the body heard and seen, the scene clock and its pacing.
sigtrack_add_test(test_sim_live_feed SOURCES test_body_yaw_feed.cpp
  DEPS sigtrack::sim_live sigtrack::proto LABELS unit TIMEOUT 60)
sigtrack_add_test(test_sim_live_audio SOURCES test_live_audio.cpp
  DEPS sigtrack::sim_live sigtrack::geometry PkgConfig::SNDFILE LABELS unit TIMEOUT 120)
sigtrack_add_test(test_sim_live_video SOURCES test_live_video.cpp
  DEPS sigtrack::sim_live_video sigtrack::geometry LABELS unit TIMEOUT 120)

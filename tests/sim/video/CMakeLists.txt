# StereoBM (calib3d, part of libopencv-dev) checks that the rendered pair has matchable texture.
sigtrack_add_test(test_sim_video SOURCES test_video.cpp
  DEPS sigtrack::sim_video sigtrack::video_sources opencv_calib3d LABELS unit TIMEOUT 60)

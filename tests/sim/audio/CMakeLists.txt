sigtrack_add_test(test_sim_audio_hrir SOURCES test_hrir.cpp DEPS sigtrack::sim_audio LABELS unit
  TIMEOUT 60)
sigtrack_add_test(test_sim_audio_render SOURCES test_render.cpp DEPS sigtrack::sim_audio
  LABELS unit TIMEOUT 60)
sigtrack_add_test(test_sim_audio_motor_noise SOURCES test_motor_noise.cpp DEPS sigtrack::sim_audio
  LABELS unit TIMEOUT 60)

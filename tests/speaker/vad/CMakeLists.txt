sigtrack_add_test(test_speaker_vad SOURCES test_vad.cpp
  DEPS sigtrack::speaker_vad sigtrack::sim_audio PkgConfig::SNDFILE LABELS unit TIMEOUT 60)

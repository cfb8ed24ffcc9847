sigtrack_add_test(test_audition_harmonics_grouping SOURCES test_grouping.cpp
  DEPS sigtrack::audition_harmonics LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_harmonics_tracks SOURCES test_tracks.cpp
  DEPS sigtrack::audition_harmonics LABELS unit TIMEOUT 120)
sigtrack_add_test(test_audition_harmonics_separation SOURCES test_separation.cpp
  DEPS sigtrack::audition_harmonics LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_harmonics_config SOURCES test_harmonics_config.cpp
  DEPS sigtrack::audition_harmonics sigtrack::config LABELS unit TIMEOUT 60)
# Recorded speech (Debian's Asterisk prompts) through sim/audio's soxr loader: tests only.
sigtrack_add_test(test_audition_harmonics_speech SOURCES test_speech.cpp
  DEPS sigtrack::audition_harmonics sigtrack::sim_audio LABELS integration TIMEOUT 120)
sigtrack_add_test(test_audition_harmonics_multi_f0 SOURCES test_multi_f0.cpp
  DEPS sigtrack::audition_harmonics LABELS unit TIMEOUT 60)

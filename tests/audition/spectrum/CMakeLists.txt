sigtrack_add_test(test_audition_spectrum_stft SOURCES test_stft.cpp
  DEPS sigtrack::audition_spectrum LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_spectrum_peaks SOURCES test_peaks.cpp
  DEPS sigtrack::audition_spectrum LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_spectrum_noise_floor SOURCES test_noise_floor.cpp
  DEPS sigtrack::audition_spectrum LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_spectrum_config SOURCES test_spectrum_config.cpp
  DEPS sigtrack::audition_spectrum sigtrack::config LABELS unit TIMEOUT 60)

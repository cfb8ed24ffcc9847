# audition/spectrum: STFT (FFTW), the adaptive noise floor and spectral peaks (issue 4, steps 1-2).
sigtrack_add_module_part(audition spectrum
  SOURCES src/real_fft.cpp src/stft.cpp src/noise_floor.cpp src/peaks.cpp src/spectrum_config.cpp
  DEPS sigtrack::sources sigtrack::clock sigtrack::config
  PRIVATE_DEPS PkgConfig::FFTW3F)

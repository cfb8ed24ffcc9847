# Resampling to the feature rate (libsoxr) and MFCC features (FFTW): mel filterbank, log, DCT,
# deltas, cepstral mean (and variance) normalisation; FFT convolution (simulated rooms).
sigtrack_add_module_part(speaker features
  SOURCES src/resampler.cpp src/mfcc.cpp src/mfcc_config.cpp src/convolution.cpp
  DEPS sigtrack::config
  PRIVATE_DEPS PkgConfig::SOXR PkgConfig::FFTW3F fmt::fmt)

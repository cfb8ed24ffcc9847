sigtrack_add_test(test_speaker_mfcc SOURCES test_mfcc.cpp
  DEPS sigtrack::speaker_features LABELS unit TIMEOUT 60)
sigtrack_add_test(test_speaker_resampler SOURCES test_resampler.cpp
  DEPS sigtrack::speaker_features LABELS unit TIMEOUT 60)

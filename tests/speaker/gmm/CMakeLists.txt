sigtrack_add_test(test_speaker_gmm SOURCES test_gmm.cpp
  DEPS sigtrack::speaker_gmm opencv_ml LABELS unit TIMEOUT 60)

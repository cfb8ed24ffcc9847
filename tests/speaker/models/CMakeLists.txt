sigtrack_add_test(test_speaker_database SOURCES test_database.cpp
  DEPS sigtrack::speaker_models LABELS unit TIMEOUT 60)

# Speaker identification on real speech (the Asterisk voices) and the streaming pipeline.
function(sigtrack_speaker_accuracy_test name source timeout labels)
  sigtrack_add_test(${name} SOURCES ${source}
    DEPS sigtrack::speaker_pipeline sigtrack::sim_audio PkgConfig::SNDFILE
    LABELS ${labels} TIMEOUT ${timeout})
  target_compile_definitions(${name} PRIVATE SIGTRACK_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
sigtrack_speaker_accuracy_test(test_speaker_accuracy test_accuracy.cpp 600 integration)
sigtrack_speaker_accuracy_test(test_speaker_pipeline test_pipeline.cpp 120 unit)
sigtrack_speaker_accuracy_test(test_speaker_simulated test_simulated.cpp 600 integration)
sigtrack_speaker_accuracy_test(test_speaker_speech_features test_speech_features.cpp 60 unit)

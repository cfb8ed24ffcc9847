# The sig-speaker executable run as a child process: the database commands, batch mode, bad input.
sigtrack_add_test(test_sig_speaker SOURCES test_sig_speaker.cpp
  DEPS sigtrack::speaker_features sigtrack::eventlog sigtrack::sim_audio PkgConfig::SNDFILE
       Boost::headers
  LABELS integration TIMEOUT 300)
if(TARGET sig-speaker)
  add_dependencies(test_sig_speaker sig-speaker)
endif()

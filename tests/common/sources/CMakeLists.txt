# Sources: URI parsing, and the file backends on data Debian ships (alsa-utils, opencv-doc).
sigtrack_add_test(test_input_uri SOURCES test_input_uri.cpp DEPS sigtrack::sources LABELS unit
  TIMEOUT 30)
sigtrack_add_test(test_audio_source SOURCES test_audio_source.cpp
  DEPS sigtrack::sources PkgConfig::SNDFILE LABELS unit TIMEOUT 60)
sigtrack_add_test(test_video_source SOURCES test_video_source.cpp DEPS sigtrack::sources
  LABELS unit TIMEOUT 60)
sigtrack_add_test(test_stereo_source SOURCES test_stereo_source.cpp DEPS sigtrack::sources
  LABELS unit TIMEOUT 60)

# Sources: URI parsing, and the file backends on data Debian ships (alsa-utils, opencv-doc).
sigtrack_add_test(test_input_uri SOURCES test_input_uri.cpp DEPS sigtrack::sources LABELS unit
  TIMEOUT 30)
sigtrack_add_test(test_audio_source SOURCES test_audio_source.cpp
  DEPS sigtrack::sources PkgConfig::SNDFILE LABELS unit TIMEOUT 60)
sigtrack_add_test(test_video_source SOURCES test_video_source.cpp DEPS sigtrack::video_sources
  LABELS unit TIMEOUT 60)
sigtrack_add_test(test_stereo_source SOURCES test_stereo_source.cpp DEPS sigtrack::video_sources
  LABELS unit TIMEOUT 60)
# alsa: without a sound card: alsa-lib's file plugin over "null" (the real path), and a simulated
# card behind the CapturePcm seam (overruns, suspends, stalls). Uses the backend's private header.
sigtrack_add_test(test_alsa_source SOURCES test_alsa_source.cpp
  DEPS sigtrack::sources PkgConfig::ALSA spdlog::spdlog LABELS unit TIMEOUT 60)
target_include_directories(test_alsa_source PRIVATE ${PROJECT_SOURCE_DIR}/common/src/sources)
target_compile_definitions(test_alsa_source PRIVATE
  SIGTRACK_ALSA_DSNOOP_CONFIG="${PROJECT_SOURCE_DIR}/config/alsa/asoundrc-dsnoop")

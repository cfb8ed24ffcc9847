# Voice activity detection on 10 ms frames: WebRTC's GMM detector (libwebrtc-audio-processing)
# or a documented energy rule with an adaptive floor and hangover.
sigtrack_add_module_part(speaker vad SOURCES src/vad.cpp src/vad_config.cpp
  DEPS sigtrack::config
  PRIVATE_DEPS PkgConfig::WEBRTC_APM)

# sim/audio: the binaural renderer (issue 3) — HRIR sets (SOFA via libmysofa, rigid sphere),
# block FFT convolution with crossfaded HRIRs, image-source room, late tail, background noise.
add_library(sigtrack_sim_audio STATIC src/hrir.cpp src/binaural.cpp src/voice.cpp
  src/motor_noise.cpp)
target_include_directories(sigtrack_sim_audio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sigtrack_sim_audio PRIVATE PkgConfig::MYSOFA PkgConfig::FFTW3F
  PkgConfig::SOXR PkgConfig::SNDFILE)
sigtrack_project_target(sigtrack_sim_audio)
set_target_properties(sigtrack_sim_audio PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(sigtrack::sim_audio ALIAS sigtrack_sim_audio)

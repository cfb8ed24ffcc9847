sigtrack_add_test(test_sim_scene_audio SOURCES test_scene_audio.cpp
  DEPS sigtrack::sim_render sigtrack::eventlog PkgConfig::SNDFILE Boost::boost fmt::fmt
  OpenSSL::Crypto LABELS unit TIMEOUT 180)
add_dependencies(test_sim_scene_audio sig-scene)

sigtrack_add_test(test_sim_scene SOURCES test_scene.cpp test_bundled_scenes.cpp
  DEPS sigtrack::sim_scene PkgConfig::SNDFILE LABELS unit TIMEOUT 30)
target_compile_definitions(test_sim_scene PRIVATE SIGTRACK_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

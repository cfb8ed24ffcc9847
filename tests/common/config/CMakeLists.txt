sigtrack_add_test(test_config
  SOURCES test_config.cpp test_overrides.cpp test_deployment.cpp test_config_files.cpp
  DEPS sigtrack::config
  TIMEOUT 60)
# For running the binary outside ctest (ctest sets SIGTRACK_SOURCE_DIR).
target_compile_definitions(test_config PRIVATE SIGTRACK_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

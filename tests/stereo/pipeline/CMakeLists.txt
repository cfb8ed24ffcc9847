# The pipeline on simulated scenes (sim/video renders the pairs; truth from sim/truth).
sigtrack_add_test(test_stereo_scenes SOURCES test_scenes.cpp
  DEPS sigtrack::stereo sigtrack::sim_video sigtrack::sim_truth fmt::fmt
  LABELS integration TIMEOUT 180)
target_compile_definitions(test_stereo_scenes PRIVATE
  SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# The event, the calibration choice and the pipeline's errors.
sigtrack_add_test(test_stereo_pipeline SOURCES test_pipeline.cpp
  DEPS sigtrack::stereo sigtrack::sim_video sigtrack::sim_truth LABELS unit TIMEOUT 60)
target_compile_definitions(test_stereo_pipeline PRIVATE
  SIGTRACK_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# Scene files: YAML read with the config library (errors name file, line and key).
sigtrack_add_module_part(sim scene SOURCES scene.cpp event_noise.cpp DEPS sigtrack::geometry sigtrack::config PRIVATE_DEPS fmt::fmt)
# Where `$SIG_DATA_DIR` points when the variable is not set: ../shared beside the repo.
target_compile_definitions(sigtrack_sim_scene PRIVATE
  SIGTRACK_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared"
  # Where config/sim-events.yaml is when $SIGTRACK_CONFIG_DIR is not set.
  SIGTRACK_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

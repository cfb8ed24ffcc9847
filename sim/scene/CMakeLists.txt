# Scene files: YAML read with the config library (errors name file, line and key).
sigtrack_add_sim_part(scene SOURCES scene.cpp DEPS sigtrack::geometry sigtrack::config PRIVATE_DEPS fmt::fmt)
# Where `$SIG_DATA_DIR` points when the variable is not set: ../shared beside the repo.
target_compile_definitions(sigtrack_sim_scene PRIVATE
  SIGTRACK_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared")

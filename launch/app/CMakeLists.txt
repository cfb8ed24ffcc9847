sigtrack_add_executable(sig-launch SOURCES main.cpp
  DEPS sigtrack::launch sigtrack::config CLI11::CLI11 spdlog::spdlog fmt::fmt)
# Where `sig-launch` finds deploy/launch-*.yaml and config/ when neither --launch nor
# $SIGTRACK_DEPLOY_DIR / $SIGTRACK_CONFIG_DIR says and it does not run from an installed tree
# (<prefix>/share/sigtrack/{deploy,config}).
target_compile_definitions(sig-launch PRIVATE
  SIGTRACK_SOURCE_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  SIGTRACK_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

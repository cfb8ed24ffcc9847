# Configuration files: YAML documents read with file:line:key errors, command-line overrides,
# and the deployment file. yaml-cpp stays private (the public headers do not include it).
sigtrack_add_area(config
  SOURCES document.cpp values.cpp overrides.cpp deployment.cpp
  PRIVATE_DEPS yaml-cpp fmt::fmt)

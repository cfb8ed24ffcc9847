sigtrack_add_executable(sig-viewer SOURCES main.cpp
  DEPS sigtrack::viewer sigtrack::node sigtrack::eventlog sigtrack::wire fmt::fmt)

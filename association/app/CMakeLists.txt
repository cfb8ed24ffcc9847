sigtrack_add_executable(sig-association SOURCES main.cpp
  DEPS sigtrack::association sigtrack::node sigtrack::eventlog)

sigtrack_add_executable(sig-motor SOURCES main.cpp
  DEPS sigtrack::motor sigtrack::node sigtrack::eventlog)

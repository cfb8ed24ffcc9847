sigtrack_add_executable(sig-attention SOURCES main.cpp
  DEPS sigtrack::attention sigtrack::node sigtrack::eventlog)

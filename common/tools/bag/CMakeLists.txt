sigtrack_add_executable(sig-bag SOURCES main.cpp DEPS sigtrack::node sigtrack::eventlog sigtrack::sources sigtrack::wire)

sigtrack_add_executable(sig-probe SOURCES main.cpp DEPS sigtrack::node sigtrack::wire)

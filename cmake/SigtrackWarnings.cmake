# sigtrack_target_warnings(<target>): the project's warning set, per target (no global flags).
add_library(sigtrack_warnings INTERFACE)
target_compile_options(sigtrack_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wformat=2>)
add_library(sigtrack::warnings ALIAS sigtrack_warnings)

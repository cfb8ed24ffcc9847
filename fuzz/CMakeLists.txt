# libFuzzer targets (clang only): configure with -DSIGTRACK_FUZZ=ON and CXX=clang++.
include(${CMAKE_CURRENT_LIST_DIR}/log_reader.cmake)

# libFuzzer targets (clang only): configure with -DSIGTRACK_FUZZ=ON and CXX=clang++.

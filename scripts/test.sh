#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
#   bash scripts/test.sh              full suite (gcc build + clang ASan/UBSan fuzz build)
#   bash scripts/test.sh -L unit      only tests with that ctest label (fast loop)
#   SIGTRACK_SANITIZE=1 bash scripts/test.sh   main build with ASan+UBSan too
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

JOBS=${JOBS:-$(nproc)}
BUILD=${BUILD_DIR:-build}
SAN=OFF
[ "${SIGTRACK_SANITIZE:-0}" = "1" ] && SAN=ON && BUILD=${BUILD_DIR:-build-asan}

echo "== build ($BUILD, sanitizers $SAN)"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSIGTRACK_SANITIZE=$SAN
cmake --build "$BUILD" -j "$JOBS"
echo "== tests"
ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" "$@"

# Fuzz targets need clang's libFuzzer; that build also runs ASan+UBSan on the fuzzers' inputs.
if [ $# -eq 0 ] && command -v clang++-14 >/dev/null; then
  echo "== fuzz build (clang, libFuzzer + ASan/UBSan)"
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSIGTRACK_FUZZ=ON -DSIGTRACK_SANITIZE=ON -DSIGTRACK_BUILD_TESTS=ON -DSIGTRACK_BUILD_BENCHMARKS=OFF
  cmake --build build-fuzz -j "$JOBS" --target sigtrack_fuzz_all
  ctest --test-dir build-fuzz --output-on-failure -L fuzz
fi
echo "== all tests passed"

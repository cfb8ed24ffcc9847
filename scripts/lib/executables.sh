# Shared by scripts/demo.sh, record.sh, replay.sh and bench/latency.sh (sourced): the system's
# executables, from a folder of prebuilt ones or built (only these targets) in a build tree. The
# caller sets root and defines die(). Sets: targets, bin.

targets=(sig-sound sig-face sig-speaker sig-stereo sig-association sig-attention sig-motor
  sig-viewer sig-bag sig-scene sig-score)

find_executables() {  # find_executables PREBUILT_DIR BUILD_DIR [--quiet]: PREBUILT_DIR "" builds
  local prebuilt=$1 build=$2 quiet=${3:-} t
  if [ -n "$prebuilt" ]; then
    bin=$(realpath "$prebuilt")
  else
    [ -f "$build/build.ninja" ] ||
      cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
    if [ "$quiet" = --quiet ]; then
      cmake --build "$build" --target "${targets[@]}" -j "$(nproc)" >/dev/null ||
        die "the build failed (run: cmake --build $build --target ${targets[*]})"
    else
      cmake --build "$build" --target "${targets[@]}" -j "$(nproc)" ||
        die "the build failed (see above)"
    fi
    bin=$(realpath "$build")/bin
  fi
  for t in "${targets[@]}"; do [ -x "$bin/$t" ] || die "$bin/$t is missing (the build failed?)"; done
}

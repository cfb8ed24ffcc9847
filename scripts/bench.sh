#!/usr/bin/env bash
# Benchmarks: prints numbers, asserts nothing. Builds first if needed.
#   bash scripts/bench.sh            all
#   bash scripts/bench.sh transport  loopback throughput and latency (two processes)
#   bash scripts/bench.sh clock      clock-sync error under 0-20 ms jitter
#   bash scripts/bench.sh sim        scene rendering speed (x real time, one core)
# Throughput: one publisher process pinned to CPU 0, one subscriber pinned to CPU 1, ~100-byte
# events, as fast as the publisher can go. Latency: the same pair at 10 000 events/s; latency is
# the subscriber's receive time minus the publisher's capture stamp (same host, same monotonic clock).
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
BUILD=${BUILD_DIR:-build}
if [ ! -x "$BUILD/bin/sig-probe" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$BUILD" -j "$(nproc)"
fi
probe="$BUILD/bin/sig-probe"
port=${BENCH_PORT:-7190}
pin() { if command -v taskset >/dev/null && [ "$(nproc)" -ge 2 ]; then taskset -c "$1" "${@:2}"; else "${@:2}"; fi; }

pair() {  # pair <publisher args...> -- <subscriber args...>
  local pub_args=() sub_args=() seen=0
  for a in "$@"; do
    if [ "$a" = "--" ]; then seen=1; continue; fi
    if [ $seen = 0 ]; then pub_args+=("$a"); else sub_args+=("$a"); fi
  done
  local tmp; tmp=$(mktemp -d)
  pin 0 "$probe" publish --listen 127.0.0.1:$port --name sound --log-level warn "${pub_args[@]}" >"$tmp/pub" 2>"$tmp/pub.err" &
  local pid=$!
  pin 1 "$probe" subscribe --from 127.0.0.1:$port --name association --log-level warn "${sub_args[@]}" >"$tmp/sub" 2>"$tmp/sub.err" || echo "  (subscriber exit status $?: $(tail -n 2 "$tmp/sub.err"))"
  wait $pid || echo "  (publisher exit status $?: $(tail -n 2 "$tmp/pub.err"))"
  echo "  publisher:  $(cat "$tmp/pub")"
  echo "  subscriber: $(cat "$tmp/sub")"
  rm -rf "$tmp"
}

if [ "$what" = all ] || [ "$what" = transport ]; then
  echo "== transport: throughput, 2 000 000 events of ~100 bytes, full speed (publisher CPU 0, subscriber CPU 1)"
  pair --count 2000000 --rate 0 --payload-bytes 100 --deployment.transport.max_queue_frames 1000000 \
       --deployment.transport.max_queue_bytes 1073741824 -- --count 2000000 --check-order --timeout 60
  echo "== transport: latency at 10 000 events/s, 100 000 events of ~100 bytes"
  pair --count 100000 --rate 10000 --payload-bytes 100 -- --count 100000 --check-order --timeout 60
fi
if [ "$what" = all ] || [ "$what" = clock ]; then
  echo "== clock sync: error after 10 s / 60 s, offset -3.7 s, +-200 ppm, 0-20 ms symmetric jitter"
  "$BUILD/bench/bench_clock_sync" --seeds=300
fi
if [ "$what" = all ] || [ "$what" = sim ]; then
  echo "== sim: binaural rendering of 20 s of one moving talker, one core"
  "$BUILD/bench/bench_sim_audio"
  if [ -x "$BUILD/bench/bench_sim_video" ]; then
    echo "== sim: camera and stereo rendering, one core"
    "$BUILD/bench/bench_sim_video"
  fi
  echo "== sim: whole paper-2 scene (20 s, two talkers, KEMAR, room) through sig-scene render"
  tmp=$(mktemp -d)
  "$BUILD/bin/sig-scene" render config/scenes/paper2-two-speakers.yaml --out "$tmp" --log-level warn
  rm -rf "$tmp"
fi

#!/usr/bin/env bash
# Benchmarks: prints numbers, asserts nothing. Builds first if needed.
#   bash scripts/bench.sh            all
#   bash scripts/bench.sh transport  loopback throughput and latency (two processes)
#   bash scripts/bench.sh clock      clock-sync error under 0-20 ms jitter
#   bash scripts/bench.sh sim        scene rendering speed (x real time, one core)
#   bash scripts/bench.sh sound      sig-sound batch mode: real-time factor on 60 s of two talkers
#                                    (one core), and bench_audition_pipeline (per-block cost,
#                                    frame-to-event latency p50/p99)
#   bash scripts/bench.sh face       sig-face: fps and latency p50/p99, 640x480, two faces, one core
#   bash scripts/bench.sh latency    the demo's closed loop: sensor capture -> motor command p50/p99
#                                    on loopback and with 20 ms added between sensor and core hosts
#                                    (scripts/bench/latency.sh; root; not part of "all")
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
if [ "$what" = all ] || [ "$what" = sound ]; then
  # 60 s of 48 kHz stereo, two talkers speaking at once most of the time (KEMAR, RT60 0.2 s),
  # rendered once by sig-scene and reused while sig-scene is older than the render.
  if [ ! -x "$BUILD/bin/sig-sound" ] || [ ! -x "$BUILD/bin/sig-scene" ]; then
    cmake --build "$BUILD" --target sig-sound sig-scene -j "$(nproc)"
  fi
  cache="$BUILD/bench-cache/sound-60s"
  wav="$cache/render/audio.wav"
  if [ ! -f "$wav" ] || [ "$BUILD/bin/sig-scene" -nt "$wav" ]; then
    rm -rf "$cache"
    mkdir -p "$cache"
    voices=/usr/share/asterisk/sounds
    cat >"$cache/scene.yaml" <<EOF
# bench.sh sound: two talkers at -40 and +30 deg talking together for most of 60 s.
duration_s: 60
seed: 4
room: {size_m: [6.0, 5.0, 2.7], rt60_s: 0.2, noise_level_db: 35}
robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: kemar, sphere_radius_m: 0.09}
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
  - name: a
    face_images: [\$SIG_DATA_DIR/data/orl_faces/s5/6.pgm]
    voice: [$voices/en_US_f_Allison/demo-instruct.wav, $voices/en_US_f_Allison/priv-callee-options.wav]
    face_width_m: 0.16
    f0_hz: 200
    trajectory: [{t_s: 0.0, x_m: 2.532, y_m: 1.214}]   # -40 deg, 2 m
    speaking: [{start_s: 0.5, end_s: 29.5}, {start_s: 30.0, end_s: 59.5}]
    looking_away: []
    arm_out: []
  - name: b
    face_images: [\$SIG_DATA_DIR/data/orl_faces/s12/6.pgm]
    voice: [$voices/it_IT_m_Carlo/demo-instruct.wav, $voices/it_IT_m_Carlo/priv-callee-options.wav]
    face_width_m: 0.15
    f0_hz: 110
    trajectory: [{t_s: 0.0, x_m: 2.732, y_m: 3.500}]   # +30 deg, 2 m
    speaking: [{start_s: 1.0, end_s: 20.0}, {start_s: 20.5, end_s: 59.0}]
    looking_away: []
    arm_out: []
body_yaw: [{t_s: 0.0, yaw_deg: 0}, {t_s: 60.0, yaw_deg: 0}]
occluders: []
EOF
    echo "== sound: rendering the 60 s two-talker scene once (sig-scene, kept in $cache)"
    "$BUILD/bin/sig-scene" render "$cache/scene.yaml" --out "$cache/render" --channels 2 \
      --skip-video --log-level warn
  fi
  echo "== sound: sig-sound --pace fast --events-out on 60 s of 48 kHz stereo, two talkers, one core (CPU 0)"
  echo "   (wall: the whole process, start-up included; loop: sig-sound's own figure for reading,"
  echo "   processing and writing, from its last log line)"
  tmp=$(mktemp -d)
  for run in "harmonic_srp sphere jsonl" "harmonic_srp sphere siglog" "paper epipolar jsonl" \
             "paper sphere jsonl" "paper sphere siglog" "paper sofa jsonl" \
             "gcc_phat sphere jsonl" "gcc_phat sofa jsonl"; do
    set -- $run
    start=$(date +%s.%N)
    pin 0 "$BUILD/bin/sig-sound" --input "$wav" --pace fast --events-out "$tmp/ev.$3" \
      --audition.localization.method "$1" --audition.localization.head_model "$2" \
      --log-level info 2>"$tmp/log"
    end=$(date +%s.%N)
    loop=$(grep "end of input" "$tmp/log" | sed -n 's/.* \([0-9]*\)x real time.*/\1/p')
    events=$(grep "end of input" "$tmp/log" | sed -n 's/.* \([0-9]*\) sound events.*/\1/p')
    awk -v a="$start" -v b="$end" -v n="$events" -v m="$1/$2 -> .$3" -v l="$loop" 'BEGIN {
      w = b - a; printf "  %-24s %5.2f s wall: %4.0fx real time (loop: %sx), %d events\n", m, w, 60 / w, l, n }'
  done
  rm -rf "$tmp"
  if [ -x "$BUILD/bench/bench_audition_pipeline" ]; then
    echo "== sound: AuditionPipeline::process per block and frame-to-event latency, one core (CPU 0)"
    pin 0 "$BUILD/bench/bench_audition_pipeline"
  fi
fi
if [ "$what" = all ] || [ "$what" = face ]; then
  # sig-face (issue 5): 640x480, two faces (1.5 m, 3 m), detection + identification, one core.
  if [ -x "$BUILD/bench/bench_face" ]; then
    echo "== face: FacePipeline::process per frame (fps, latency p50/p99), one core (CPU 0)"
    pin 0 "$BUILD/bench/bench_face"
  fi
fi
if [ "$what" = latency ]; then
  echo "== latency: the demo's closed loop, sensor capture -> motor command (scripts/bench/latency.sh)"
  BUILD_DIR=$BUILD bash scripts/bench/latency.sh
fi

#!/usr/bin/env bash
# The demo (issue 11): all eight nodes on the bundled default scene, closed loop, over real TCP on
# loopback. Sets up, builds what it needs, lists the executables, prepares the face and speaker
# databases (cached in out/cache/), then runs
#   sig-bag record  (every topic)        sig-association (time master, streams)
#   sig-motor       (sim backend)        sig-attention   (focus of attention -> motor commands)
#   sig-viewer      (headless: video + PNGs)
#   sig-sound, sig-face, sig-speaker, sig-stereo on `--input sim:SCENE`: the live simulator renders
#     the scene as it goes with the body yaw from sig-motor's states, all from one --start-time-ns
# for the scene's 20 s, stops everything, and writes a report (tracking scores against the truth
# seen from the body as it turned, the focus-of-attention timeline, end-to-end latency) into
# out/demo/report.md and prints it.
#
# Environment: SIGTRACK_BUILD_DIR (default build), SIGTRACK_DEMO_SCENE (default the paper-2 scene),
# SIGTRACK_DEMO_DEPLOYMENT (default config/deployment.yaml), SIGTRACK_DEMO_BIN (use the
# executables of this folder and build nothing), SIGTRACK_DEMO_SKIP_SETUP=1 (no apt step).
# Output: out/demo/ (viewer video + PNGs, run.siglog + run.jsonl, logs/, report.md).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
t_begin=$(date +%s.%N)

build=${SIGTRACK_BUILD_DIR:-build}
scene=$(realpath "${SIGTRACK_DEMO_SCENE:-config/scenes/paper2-two-speakers.yaml}")
deployment=$(realpath "${SIGTRACK_DEMO_DEPLOYMENT:-config/deployment.yaml}")
export SIGTRACK_CONFIG_DIR=${SIGTRACK_CONFIG_DIR:-$root/config}
if [ -z "${SIG_DATA_DIR:-}" ] && [ -d ../shared ]; then
  SIG_DATA_DIR=$(realpath ../shared)
fi
export SIG_DATA_DIR=${SIG_DATA_DIR:-}
targets=(sig-sound sig-face sig-speaker sig-stereo sig-association sig-attention sig-motor
  sig-viewer sig-bag sig-scene sig-score)

die() {
  echo "demo: $*" >&2
  exit 1
}

if [ -z "${SIGTRACK_DEMO_SKIP_SETUP:-}" ]; then bash scripts/setup.sh; fi
if [ -n "${SIGTRACK_DEMO_BIN:-}" ]; then
  bin=$(realpath "$SIGTRACK_DEMO_BIN")
else
  [ -f "$build/build.ninja" ] ||
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$build" --target "${targets[@]}" -j "$(nproc)" || die "the build failed (see above)"
  bin=$root/$build/bin
fi
for t in "${targets[@]}"; do [ -x "$bin/$t" ] || die "$bin/$t is missing (the build failed?)"; done

echo
echo "== executables ($bin)"
for t in "${targets[@]}"; do
  printf '  %-16s %s\n' "$t" "$("$bin/$t" --help 2>&1 | head -n 1 | cut -c1-100)"
done

out=out/demo
cache=out/cache
rm -rf "$out"
mkdir -p "$out/logs" "$out/png" "$cache"

# ---------------------------------------------------------------- prerequisites (cached)
# A cache entry is rebuilt when one of its inputs is newer.
stale() {  # stale TARGET DEPENDENCY...
  [ -e "$1" ] || return 0
  local t=$1
  shift
  for d in "$@"; do [ "$d" -nt "$t" ] && return 0; done
  return 1
}
lists_mr_b() {  # lists_mr_b COMMAND...: the database lists both people (read whole: no SIGPIPE)
  local listing
  listing=$("$@" 2>/dev/null) || return 1
  grep -qw mr_a <<<"$listing" && grep -qw mr_b <<<"$listing"
}
echo
echo "== prerequisites (cached in $cache/)"
orl=$SIG_DATA_DIR/data/orl_faces
faces=$cache/faces.db
# The databases are kept while their parameter file is unchanged and the program still reads them.
if stale "$faces" "$SIGTRACK_CONFIG_DIR/face.yaml" ||
  ! lists_mr_b "$bin/sig-face" --db "$faces" list; then
  [ -d "$orl" ] ||
    die "$orl is missing: set SIG_DATA_DIR to the folder holding data/orl_faces (DATA.md)"
  rm -f "$faces"
  # Images 1..5 of a subject are for enrolment; the scene shows 6..10 (its header comment).
  {
    "$bin/sig-face" --db "$faces" enroll --name mr_a "$orl"/s5/{1,2,3,4,5}.pgm &&
      "$bin/sig-face" --db "$faces" enroll --name mr_b "$orl"/s12/{1,2,3,4,5}.pgm
  } >"$cache/face-enroll.log" 2>&1 || {
    rm -f "$faces"
    die "face enrolment failed: $cache/face-enroll.log"
  }
  echo "  face database $faces: mr_a = ORL s5 1..5, mr_b = ORL s12 1..5"
else
  echo "  face database $faces (cached)"
fi
snd=/usr/share/asterisk/sounds
speakers=$cache/speakers.db
if stale "$speakers" "$SIGTRACK_CONFIG_DIR/speaker.yaml" ||
  ! lists_mr_b "$bin/sig-speaker" --db "$speakers" list; then
  for v in fr_CA_f_June ru_RU_f_IvrvoiceRU it_IT_f_Menardi it_IT_m_Carlo en_US_f_Allison; do
    [ -d "$snd/$v" ] || die "$snd/$v is missing: install the Asterisk voices (scripts/setup.sh)"
  done
  rm -f "$speakers"
  # The background model on the voices nobody in the scene has; mr_a and mr_b enrolled on the
  # first 5 minutes of Carlo's and Allison's files (the enrolment rule of sim/README.md: files in
  # byte order of their path; the scene only uses files that start after 300 s).
  {
    "$bin/sig-speaker" --db "$speakers" train-ubm --max-seconds 300 \
      "$snd/fr_CA_f_June" "$snd/ru_RU_f_IvrvoiceRU" "$snd/it_IT_f_Menardi" &&
      "$bin/sig-speaker" --db "$speakers" enroll --name mr_a --max-seconds 300 "$snd/it_IT_m_Carlo" &&
      "$bin/sig-speaker" --db "$speakers" enroll --name mr_b --max-seconds 300 "$snd/en_US_f_Allison"
  } >"$cache/speaker-enroll.log" 2>&1 || {
    rm -f "$speakers"
    die "speaker database failed: $cache/speaker-enroll.log"
  }
  echo "  speaker database $speakers: UBM on June, IvrvoiceRU, Menardi; mr_a = Carlo, mr_b = Allison"
else
  echo "  speaker database $speakers (cached)"
fi
duration_s=$(sed -n 's/^duration_s: *\([0-9.]*\).*/\1/p' "$scene")
[ -n "$duration_s" ] || die "$scene: no duration_s"

# ---------------------------------------------------------------- the nodes
declare -A pids=()
order=()
cleanup() {
  local n
  for n in "${order[@]}"; do
    kill -TERM "${pids[$n]}" 2>/dev/null || true
  done
  for n in "${order[@]}"; do
    # A node that has not stopped 5 s after SIGTERM is killed.
    for _ in $(seq 50); do kill -0 "${pids[$n]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${pids[$n]}" 2>/dev/null || true
    wait "${pids[$n]}" 2>/dev/null || true
  done
  order=()
}
trap 'cleanup' EXIT
trap 'echo "demo: interrupted" >&2; exit 130' INT TERM

port_of() {  # the node's port in the deployment file (flow or block style)
  python3 "$root/scripts/demo/deployment_port.py" "$deployment" "$1"
}
for n in bag association motor attention viewer sound face speaker stereo; do
  p=$(port_of "$n")
  if (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
    die "port $p (node $n) is in use: stop what listens there or give SIGTRACK_DEMO_DEPLOYMENT"
  fi
done

start_node() {  # start_node NAME PROGRAM ARGS...
  local name=$1 prog=$2
  shift 2
  "$bin/$prog" --deployment "$deployment" --name "$name" "$@" \
    >"$out/logs/$name.out" 2>"$out/logs/$name.log" &
  pids[$name]=$!
  order=("$name" "${order[@]}")  # stopped in reverse start order
}
# Waits until the node's log has a line matching PATTERN (default: it publishes, i.e. its port is
# open), or fails at once if the node died.
await_log() {  # await_log NAME [PATTERN] [TIMEOUT_S]
  local name=$1 pattern=${2:-publishing on} limit=${3:-30} i
  for ((i = 0; i < limit * 20; i++)); do
    grep -q -- "$pattern" "$out/logs/$name.log" 2>/dev/null && return 0
    kill -0 "${pids[$name]}" 2>/dev/null || {
      tail -n 5 "$out/logs/$name.log" >&2
      die "node $name died while starting (log: $out/logs/$name.log)"
    }
    sleep 0.05
  done
  die "node $name: no '$pattern' in its log after $limit s (log: $out/logs/$name.log)"
}
how_ended() {  # how_ended STATUS: "exited with status N" or "was killed by signal NAME"
  if [ "$1" -gt 128 ]; then
    echo "was killed by signal $(kill -l $(($1 - 128)))"
  else
    echo "exited with status $1"
  fi
}
check_alive() {
  local n
  for n in "$@"; do
    if ! kill -0 "${pids[$n]}" 2>/dev/null; then
      wait "${pids[$n]}" && rc=0 || rc=$?
      tail -n 5 "$out/logs/$n.log" >&2
      die "node $n $(how_ended "$rc") during the run (log: $out/logs/$n.log)"
    fi
  done
}

echo
echo "== the nodes ($(basename "$deployment"), loopback TCP): logs in $out/logs/"
# One start time for the sensors on the shared (monotonic) clock, far enough ahead for every node
# to start, load its models and connect (all start in parallel, in dependency order: the time
# master first, the recorder, the consumers, then the sensors).
lead_s=${SIGTRACK_DEMO_LEAD_S:-15}
start_ns=$(python3 -c "import time; print(time.monotonic_ns() + int($lead_s * 1e9))")
echo "$start_ns" >"$out/start_time_ns"
start_node association sig-association
await_log association
start_node bag sig-bag record --out "$out/run.siglog" \
  --from association attention motor sound face speaker stereo
# The simulated body turns within the scene robot's own yaw limits (the scene's yaw_limits_deg).
read -r yaw_min yaw_max < <(python3 - "$scene" <<'PY'
import re, sys
m = re.search(r"^\s*yaw_limits_deg:\s*\[\s*([-0-9.]+)\s*,\s*([-0-9.]+)\s*\]",
              open(sys.argv[1]).read(), re.M)
print(*(m.groups() if m else ("-90", "90")))
PY
)
start_node motor sig-motor --backend sim --motor.limits.min_yaw_deg "$yaw_min" \
  --motor.limits.max_yaw_deg "$yaw_max"
start_node attention sig-attention
start_node viewer sig-viewer --no-window --video "$out/viewer.mp4" --png-dir "$out/png" \
  --png-every 2000
# The camera nodes are the heavy ones on 2 shared cores; so that they keep up in real time:
# sig-face without the full-resolution tiles for small faces (faces within ~2.3 m are found in
# one pass; the scene's people stand at 1.8-2 m), sig-stereo at 5 pairs/s instead of 30
# (SIGTRACK_DEMO_STEREO_FPS).
demo_note="demo settings: sig-motor yaw limits [$yaw_min, $yaw_max] deg (the scene's robot);"
demo_note+=" sig-face --face.detection.yunet.small_face_tiles false;"
demo_note+=" sig-stereo --source.fps ${SIGTRACK_DEMO_STEREO_FPS:-5};"
demo_note+=" sensors started ${lead_s} s ahead of the scene"
sim_input=(--input "sim:$scene" --start-time-ns "$start_ns")
start_node sound sig-sound "${sim_input[@]}"
start_node speaker sig-speaker "${sim_input[@]}" --db "$speakers"
start_node face sig-face "${sim_input[@]}" --db "$faces" \
  --face.detection.yunet.small_face_tiles false
start_node stereo sig-stereo "${sim_input[@]}" --source.fps "${SIGTRACK_DEMO_STEREO_FPS:-5}"
await_log motor
await_log attention
# The viewer only subscribes (it publishes nothing): ready once it hears association.
await_log viewer "subscribed to 'association'"
# A sensor is ready when its simulator source is open (it then waits for the start time; its
# port opens with its first event).
for n in sound face speaker stereo; do await_log "$n" "info input sim:"; done
# The recorder is ready once it is subscribed to the nodes that publish before the start.
for n in association attention motor; do await_log bag "subscribed to '$n'"; done
now_ns=$(python3 -c "import time; print(time.monotonic_ns())")
if [ "$now_ns" -lt "$start_ns" ]; then
  echo "  all nine processes up $(((start_ns - now_ns) / 1000000)) ms before the scene's start"
else
  echo "  warning: the sensors were ready only $(((now_ns - start_ns) / 1000000)) ms after the" \
    "scene's start (they join it late; raise SIGTRACK_DEMO_LEAD_S)"
fi
echo "  the scene ($duration_s s) starts at monotonic $start_ns ns"

# Run until every sensor has reached the end of the scene (they exit at the end of their input).
sensors=(sound face speaker stereo)
limit_s=$(python3 -c "print(int($duration_s + $lead_s + 60))")
t0=$SECONDS
while :; do
  left=0
  for n in "${sensors[@]}"; do
    if kill -0 "${pids[$n]}" 2>/dev/null; then
      left=1
    else
      wait "${pids[$n]}" && rc=0 || rc=$?
      [ "$rc" -eq 0 ] || {
        tail -n 5 "$out/logs/$n.log" >&2
        die "node $n $(how_ended "$rc") before the end of the scene (log: $out/logs/$n.log)"
      }
    fi
  done
  check_alive bag association motor attention viewer
  [ "$left" -eq 0 ] && break
  [ $((SECONDS - t0)) -lt "$limit_s" ] || die "the sensors did not finish within $limit_s s"
  sleep 0.2
done
echo "  the sensors reached the end of the scene"
# Association publishes a moment once its delay has passed and the recorder flushes every 0.2 s:
# wait until the scene's end is older than both (the time is the condition here).
delay_ms=$(sed -n 's/^ *delay_ms: *\([0-9.]*\).*/\1/p' "$SIGTRACK_CONFIG_DIR/association.yaml" | head -n 1)
python3 - "$start_ns" "$duration_s" "${delay_ms:-200}" <<'PY'
import sys, time
start, duration_s, delay_ms = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
until = start + int((duration_s + delay_ms / 1000 + 0.5) * 1e9)
time.sleep(max(0, (until - time.monotonic_ns()) / 1e9))
PY
check_alive bag association motor attention viewer
cleanup
trap - EXIT
echo "  all nodes stopped"

# ---------------------------------------------------------------- the report
"$bin/sig-bag" convert "$out/run.siglog" "$out/run.jsonl" >"$out/logs/convert.log" 2>&1 ||
  die "sig-bag convert failed: $out/logs/convert.log"
"$bin/sig-bag" info "$out/run.siglog" >"$out/run-info.txt" 2>>"$out/logs/convert.log" || true
# The snapshots in scene time (capture time minus the start) for sig-score against the truth.
python3 scripts/demo/report.py scene-time "$out/run.jsonl" "$start_ns" "$out/snapshots-scene.jsonl"
# The truth seen from the body as it really turned (the recorded motor states), not the script.
"$bin/sig-scene" truth "$scene" --motor-log "$out/run.siglog" --start-time-ns "$start_ns" \
  --out "$out/truth-closed-loop.jsonl" >"$out/logs/truth.log" 2>&1 ||
  die "sig-scene truth failed: $out/logs/truth.log"
"$bin/sig-score" --truth "$out/truth-closed-loop.jsonl" --events "$out/snapshots-scene.jsonl" \
  --kind streams --json "$out/score-streams.json" >"$out/score-streams.txt" 2>"$out/logs/score.log" ||
  die "sig-score failed: $out/logs/score.log"
t_end=$(date +%s.%N)
python3 scripts/demo/report.py report --log "$out/run.jsonl" --start-ns "$start_ns" \
  --duration-s "$duration_s" --scene "$scene" --deployment "$deployment" \
  --score "$out/score-streams.txt" --truth "$out/truth-closed-loop.jsonl" --delay-ms "${delay_ms:-200}" \
  --note "$demo_note" --out-dir "$out" \
  --wall-s "$(python3 -c "print(round($t_end - $t_begin, 1))")" >"$out/report.md"
echo
cat "$out/report.md"

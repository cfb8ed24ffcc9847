#!/usr/bin/env bash
# Records a live session (issue 11): runs the whole system (the eight nodes, closed loop) and keeps
# in one folder everything a regression replay (scripts/replay.sh) needs:
#
#   media/sound.wav (+ .time.yaml)      the microphone channels sig-sound read, float WAV, and the
#                                       capture time of the first sample
#   media/face.mkv (+ .time.yaml)       the camera frames sig-face read (FFV1, lossless) and each
#                                       frame's capture time
#   media/stereo-left.mkv, stereo-right.mkv (+ .time.yaml)   the stereo pairs sig-stereo read
#   run.siglog, run.jsonl               the event log of every topic (sig-bag), motor states included
#   manifest.yaml                       what is where, the start time, the databases used
#   truth.jsonl, score-streams.txt      (simulated scenes) the scene's truth for the body yaw of the
#                                       run (sig-scene truth) and the live run's scores
#   logs/                               every node's log
#
# The sensor nodes record with `--record-dir` (sources/recorder.hpp): what they actually read,
# with the capture times they stamped. Only sig-sound records the microphones; sig-speaker reads
# the same WAV on replay.
#
#   scripts/record.sh [--scene SCENE.yaml] [--out DIR]
#       a bundled scene through the live simulator (default: the paper-2 scene); the simulated body
#       turns as sig-motor drives it, as in scripts/demo.sh
#   scripts/record.sh --live --sound-input alsa:sig_ears --face-input camera:0 \
#       --stereo-input sbs:camera:1 [--speaker-input alsa:...] [--motor-backend sysfs] \
#       [--duration S] [--out DIR]
#       the robot's own devices; runs for --duration seconds (default: until Ctrl-C)
#
# Options for both: --face-db FILE, --speaker-db FILE (default: the scene's people's databases,
# built if missing; for --live the demo scene's), --no-stereo, --deployment FILE.
# Environment: SIGTRACK_BUILD_DIR (default build), SIGTRACK_BIN (use the executables of this
# folder, build nothing), SIGTRACK_RECORD_LEAD_S (seconds between starting the nodes and the
# sensors' common start, default 15), SIGTRACK_RECORD_STEREO_FPS (simulated stereo pairs per
# second, default 5 as in the demo).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
t_begin=$(date +%s.%N)

die() {
  echo "record: $*" >&2
  exit 1
}
usage() {
  sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  exit "${1:-0}"
}

scene=config/scenes/paper2-two-speakers.yaml
out=out/record
live=0
sound_input="" face_input="" stereo_input="" speaker_input="" duration_s=""
motor_backend=sim
face_db="" speaker_db=""
with_stereo=1
deployment=config/deployment.yaml
while [ $# -gt 0 ]; do
  case $1 in
    --scene) scene=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --live) live=1; shift ;;
    --sound-input) sound_input=$2; shift 2 ;;
    --face-input) face_input=$2; shift 2 ;;
    --stereo-input) stereo_input=$2; shift 2 ;;
    --speaker-input) speaker_input=$2; shift 2 ;;
    --motor-backend) motor_backend=$2; shift 2 ;;
    --duration) duration_s=$2; shift 2 ;;
    --face-db) face_db=$2; shift 2 ;;
    --speaker-db) speaker_db=$2; shift 2 ;;
    --no-stereo) with_stereo=0; shift ;;
    --deployment) deployment=$2; shift 2 ;;
    -h | --help) usage 0 ;;
    *) echo "record: unknown option '$1'" >&2; usage 2 ;;
  esac
done
deployment=$(realpath "$deployment")
export SIGTRACK_CONFIG_DIR=${SIGTRACK_CONFIG_DIR:-$root/config}
if [ -z "${SIG_DATA_DIR:-}" ] && [ -d ../shared ]; then SIG_DATA_DIR=$(realpath ../shared); fi
export SIG_DATA_DIR=${SIG_DATA_DIR:-}
if [ "$live" -eq 1 ]; then
  [ -n "$sound_input" ] || die "--live needs --sound-input (e.g. alsa:sig_ears)"
  [ -n "$face_input" ] || die "--live needs --face-input (e.g. camera:0)"
  [ "$with_stereo" -eq 0 ] || [ -n "$stereo_input" ] ||
    die "--live needs --stereo-input (e.g. sbs:camera:1) or --no-stereo"
  speaker_input=${speaker_input:-$sound_input}
else
  scene=$(realpath "$scene")
  [ -f "$scene" ] || die "no scene $scene"
fi

# ---------------------------------------------------------------- executables
# shellcheck source=scripts/lib/executables.sh
source "$root/scripts/lib/executables.sh"
find_executables "${SIGTRACK_BIN:-}" "${SIGTRACK_BUILD_DIR:-build}" --quiet

# shellcheck source=scripts/lib/nodes.sh
source "$root/scripts/lib/nodes.sh"
# shellcheck source=scripts/lib/prereqs.sh
source "$root/scripts/lib/prereqs.sh"

rm -rf "$out"
mkdir -p "$out/logs" "$out/media"
out=$(realpath "$out")
if [ -z "$face_db" ] || [ -z "$speaker_db" ]; then
  # The scene's people (for --live: the demo scene's, unless --face-db and --speaker-db name the
  # robot's own databases).
  db_scene=$(realpath "$scene")
  prepare_databases "$db_scene"
  face_db=${face_db:-$faces}
  speaker_db=${speaker_db:-$speakers}
fi
face_db=$(realpath "$face_db")
speaker_db=$(realpath "$speaker_db")
if [ "$live" -eq 0 ]; then
  duration_s=$(sed -n 's/^duration_s: *\([0-9.]*\).*/\1/p' "$scene")
  [ -n "$duration_s" ] || die "$scene: no duration_s"
fi

# ---------------------------------------------------------------- the nodes
trap 'cleanup' EXIT
stop=0
if [ "$live" -eq 1 ]; then
  trap 'echo "record: stopping" >&2; stop=1' INT TERM  # Ctrl-C ends a live recording cleanly
else
  trap 'echo "record: interrupted" >&2; exit 130' INT TERM
fi
check_ports_free bag association motor attention viewer sound face speaker stereo
sensors=(sound face speaker)
[ "$with_stereo" -eq 1 ] && sensors+=(stereo)

lead_s=${SIGTRACK_RECORD_LEAD_S:-15}
start_ns=$(python3 -c "import time; print(time.monotonic_ns() + int($lead_s * 1e9))")
start_node association sig-association
await_log association
start_node bag sig-bag record --out "$out/run.siglog" \
  --from association attention motor "${sensors[@]}"
motor_args=(--backend "$motor_backend")
if [ "$live" -eq 0 ]; then
  # The simulated body turns within the scene robot's own yaw limits (as in the demo).
  read -r yaw_min yaw_max < <(python3 - "$scene" <<'PY'
import re, sys
m = re.search(r"^\s*yaw_limits_deg:\s*\[\s*([-0-9.]+)\s*,\s*([-0-9.]+)\s*\]",
              open(sys.argv[1]).read(), re.M)
print(*(m.groups() if m else ("-90", "90")))
PY
)
  motor_args+=(--motor.limits.min_yaw_deg "$yaw_min" --motor.limits.max_yaw_deg "$yaw_max")
fi
start_node motor sig-motor "${motor_args[@]}"
start_node attention sig-attention
start_node viewer sig-viewer --no-window --video "$out/viewer.mp4"
media=$out/media
stereo_fps=${SIGTRACK_RECORD_STEREO_FPS:-5}
# The demo's settings for the camera nodes on 2 shared cores (scripts/demo.sh says why).
face_args=(--db "$face_db" --face.detection.yunet.small_face_tiles false --record-dir "$media")
if [ "$live" -eq 0 ]; then
  sim=(--input "sim:$scene" --start-time-ns "$start_ns")
  start_node sound sig-sound "${sim[@]}" --record-dir "$media"
  start_node speaker sig-speaker "${sim[@]}" --db "$speaker_db"
  start_node face sig-face "${sim[@]}" "${face_args[@]}"
  [ "$with_stereo" -eq 1 ] &&
    start_node stereo sig-stereo "${sim[@]}" --source.fps "$stereo_fps" --record-dir "$media"
else
  start_node sound sig-sound --input "$sound_input" --record-dir "$media"
  start_node speaker sig-speaker --input "$speaker_input" --db "$speaker_db"
  start_node face sig-face --input "$face_input" "${face_args[@]}"
  [ "$with_stereo" -eq 1 ] &&
    start_node stereo sig-stereo --input "$stereo_input" --record-dir "$media"
fi
await_log motor
await_log attention
await_log viewer "subscribed to 'association'"
for n in "${sensors[@]}"; do await_log "$n" "info input "; done
for n in association attention motor; do await_log bag "subscribed to '$n'"; done
echo "record: all nodes up; logs in $out/logs/"

if [ "$live" -eq 0 ]; then
  echo "record: the scene ($duration_s s) starts at monotonic $start_ns ns"
  await_sensors_end "$(python3 -c "print(int($duration_s + $lead_s + 60))")" \
    "${sensors[@]}" -- bag association motor attention viewer
  sleep_until_after "$start_ns" "$(python3 -c "print($duration_s + $(association_delay_ms) / 1000 + 0.5)")"
else
  # Live: the devices' first samples are the start (each file's sidecar has its own).
  start_ns=$(monotonic_ns)
  echo "record: recording from monotonic $start_ns ns${duration_s:+ for $duration_s s} (Ctrl-C stops)"
  t0=$SECONDS
  while [ "$stop" -eq 0 ]; do
    check_alive bag association motor attention viewer "${sensors[@]}"
    [ -n "$duration_s" ] && [ $((SECONDS - t0)) -ge "${duration_s%.*}" ] && break
    sleep 0.2
  done
  duration_s=$((SECONDS - t0))
fi
check_alive bag association motor attention viewer
cleanup
trap - EXIT INT TERM
echo "record: all nodes stopped"

# ---------------------------------------------------------------- manifest and scores
"$bin/sig-bag" convert "$out/run.siglog" "$out/run.jsonl" >"$out/logs/convert.log" 2>&1 ||
  die "sig-bag convert failed: $out/logs/convert.log"
if [ "$live" -eq 0 ]; then
  # The scene's truth seen from the body as it turned in this run (its recorded motor states).
  "$bin/sig-scene" truth "$scene" --motor-log "$out/run.siglog" --start-time-ns "$start_ns" \
    --out "$out/truth.jsonl" >"$out/logs/truth.log" 2>&1 ||
    die "sig-scene truth failed: $out/logs/truth.log"
fi
stereo_files=""
if [ "$with_stereo" -eq 1 ]; then
  stereo_files="\"media/stereo-left.mkv\", \"media/stereo-right.mkv\""
  [ -f "$media/stereo-left.mkv" ] || die "sig-stereo recorded nothing ($out/logs/stereo.log)"
fi
for f in sound.wav face.mkv; do
  [ -f "$media/$f" ] || die "no $media/$f: the sensor recorded nothing (see $out/logs/)"
done
{
  echo "# A recorded session (scripts/record.sh): scripts/replay.sh $out replays it."
  echo "format: \"sigtrack-recording 1\""
  echo "start_time_ns: $start_ns              # the sensors' common start (monotonic ns)"
  echo "duration_s: $duration_s"
  echo "source: \"$([ "$live" -eq 1 ] && echo live || echo "sim:$scene")\""
  echo "audio: \"media/sound.wav\"             # read by sig-sound and sig-speaker on replay"
  echo "camera: \"media/face.mkv\""
  echo "stereo: [$stereo_files]"
  echo "events: \"run.siglog\"                 # every topic, motor states of node 'motor' included"
  echo "motor_node: \"motor\""
  echo "face_db: \"$face_db\""
  echo "speaker_db: \"$speaker_db\""
  [ "$live" -eq 0 ] && echo "truth: \"truth.jsonl\""
  [ "$live" -eq 0 ] &&
    echo "yaw_limits_deg: [$yaw_min, $yaw_max]"
  echo "created: \"$(date -u +%Y-%m-%dT%H:%M:%SZ)\""
} >"$out/manifest.yaml"
if [ -f "$out/truth.jsonl" ]; then
  python3 scripts/demo/report.py scene-time "$out/run.jsonl" "$start_ns" "$out/snapshots-scene.jsonl"
  "$bin/sig-score" --truth "$out/truth.jsonl" --events "$out/snapshots-scene.jsonl" \
    --kind streams --json "$out/score-streams.json" >"$out/score-streams.txt" \
    2>"$out/logs/score.log" || die "sig-score failed: $out/logs/score.log"
fi
t_end=$(date +%s.%N)
echo "record: $out ($(du -sh "$out" | cut -f1)) in $(python3 -c "print(round($t_end - $t_begin, 1))") s"
ls -l "$media" | sed 's/^/  /'
if [ -f "$out/score-streams.txt" ]; then
  echo "record: tracking scores of the live run (sig-score --kind streams)"
  grep -E "MOTA|IDF1 |ID switches|azimuth \|err\| mean" "$out/score-streams.txt" | sed 's/^/  /'
fi

#!/usr/bin/env bash
# Regression replay of a recorded session (issue 11): feeds a recording's WAV and videos into the
# running nodes at recorded pace and the recording's body yaw through sig-motor's replay backend,
# so that association, attention and the viewer see what they saw live; records the new event
# log, scores it when the recording has a truth file, and compares it with the recorded run.
#
#   scripts/replay.sh DIR [--out OUT]
#       DIR is a folder of scripts/record.sh (its manifest.yaml says what is where). OUT (default
#       DIR/replay) receives run.jsonl (the event log), logs/, viewer.mp4, score-streams.txt (with a
#       truth), comparison.md and comparison.json (against DIR/run.jsonl), report.md.
#   scripts/replay.sh DIR --audio A.wav --camera C.mkv [--stereo L.mkv,R.mkv] --motor-log LOG \
#       [--truth truth.jsonl] [--face-db F] [--speaker-db S]
#       the user's own files (from the robot): any of them overrides the manifest, and a folder
#       without a manifest works with these. Each media file's .time.yaml sidecar gives its
#       capture times (sources/recording_time.hpp); without one it starts at the earliest start.
#
# The sensors are started on `--input file:... --pace realtime --start-time-ns T`: each waits
# until T (sources/recorder.hpp), T being a common new start plus the file's offset from the
# recording's start, so their capture times keep the recorded spacing. sig-motor's replay backend
# ties the motor log's first state to the moment it starts; the script starts the sensors exactly
# `lead` seconds after that moment, with the motor log cut to begin `lead` seconds before the
# recorded start. That moment is read from the replayed states themselves: over the lead the
# motor log is a time code (scripts/recording/manifest.py), so a recorded state says when the
# backend started to within the code's 2 ms; the stamp of its log line is the fallback.
#
# Environment: SIGTRACK_BUILD_DIR, SIGTRACK_BIN (as record.sh), SIGTRACK_REPLAY_LEAD_S (default
# 15: seconds for the nodes to start before the replay begins).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
t_begin=$(date +%s.%N)

die() {
  echo "replay: $*" >&2
  exit 1
}
usage() {
  sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  exit "${1:-0}"
}

[ $# -ge 1 ] || usage 2
case $1 in -h | --help) usage 0 ;; esac
dir=$(realpath "$1")
shift
[ -d "$dir" ] || die "no folder $dir"
out="" audio="" camera="" stereo="" motor_log="" truth="" face_db="" speaker_db=""
deployment=config/deployment.yaml
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift 2 ;;
    --audio) audio=$2; shift 2 ;;
    --camera) camera=$2; shift 2 ;;
    --stereo) stereo=$2; shift 2 ;;
    --motor-log) motor_log=$2; shift 2 ;;
    --truth) truth=$2; shift 2 ;;
    --face-db) face_db=$2; shift 2 ;;
    --speaker-db) speaker_db=$2; shift 2 ;;
    --deployment) deployment=$2; shift 2 ;;
    -h | --help) usage 0 ;;
    *) echo "replay: unknown option '$1'" >&2; usage 2 ;;
  esac
done
deployment=$(realpath "$deployment")
export SIGTRACK_CONFIG_DIR=${SIGTRACK_CONFIG_DIR:-$root/config}
if [ -z "${SIG_DATA_DIR:-}" ] && [ -d ../shared ]; then SIG_DATA_DIR=$(realpath ../shared); fi
export SIG_DATA_DIR=${SIG_DATA_DIR:-}

mf() {  # mf KEY [DEFAULT]: the manifest's value (empty default when there is no manifest)
  if [ -f "$dir/manifest.yaml" ]; then
    python3 "$root/scripts/recording/manifest.py" get "$dir/manifest.yaml" "$@"
  else
    echo "${2:-}"
  fi
}
in_dir() {  # a manifest path is relative to the recording's folder
  [ -z "$1" ] && return 0
  case $1 in /*) echo "$1" ;; *) echo "$dir/$1" ;; esac
}
audio=${audio:-$(in_dir "$(mf audio "")")}
camera=${camera:-$(in_dir "$(mf camera "")")}
if [ -z "$stereo" ]; then
  mapfile -t sides < <(mf stereo "")
  if [ "${#sides[@]}" -eq 2 ]; then stereo="$(in_dir "${sides[0]}"),$(in_dir "${sides[1]}")"; fi
fi
motor_log=${motor_log:-$(in_dir "$(mf events "")")}
motor_node=$(mf motor_node motor)
truth=${truth:-$(in_dir "$(mf truth "")")}
face_db=${face_db:-$(mf face_db "")}
speaker_db=${speaker_db:-$(mf speaker_db "")}
[ -f "$audio" ] || die "no audio recording '${audio}' (manifest 'audio' or --audio)"
[ -f "$camera" ] || die "no camera recording '${camera}' (manifest 'camera' or --camera)"
[ -f "$motor_log" ] || die "no motor log '${motor_log}' (manifest 'events' or --motor-log)"
[ -z "$truth" ] || [ -f "$truth" ] || die "no truth file $truth"
out=${out:-$dir/replay}

# ---------------------------------------------------------------- executables
# shellcheck source=scripts/lib/executables.sh
source "$root/scripts/lib/executables.sh"
find_executables "${SIGTRACK_BIN:-}" "${SIGTRACK_BUILD_DIR:-build}" --quiet

# shellcheck source=scripts/lib/nodes.sh
source "$root/scripts/lib/nodes.sh"
if [ -z "$face_db" ] || [ -z "$speaker_db" ]; then
  # shellcheck source=scripts/lib/prereqs.sh
  source "$root/scripts/lib/prereqs.sh"
  # The recorded scene's people (a simulated recording), else the demo scene's.
  db_scene=$(mf source "")
  case $db_scene in
    sim:*) db_scene=${db_scene#sim:} ;;
    *) db_scene=$root/config/scenes/paper2-two-speakers.yaml ;;
  esac
  prepare_databases "$db_scene"
  face_db=${face_db:-$faces}
  speaker_db=${speaker_db:-$speakers}
fi

rm -rf "$out"
mkdir -p "$out/logs"
out=$(realpath "$out")

# ---------------------------------------------------------------- times and the motor log
start_of() {  # the file's recorded start (its sidecar), empty without one
  [ -f "$1.time.yaml" ] && python3 "$root/scripts/recording/manifest.py" sidecar-start "$1" || true
}
audio_start=$(start_of "$audio")
camera_start=$(start_of "$camera")
stereo_start=""
[ -n "$stereo" ] && stereo_start=$(start_of "${stereo%%,*}")
rec_start=$(mf start_time_ns "")
if [ -z "$rec_start" ]; then  # the earliest sensor start
  rec_start=$(printf '%s\n' $audio_start $camera_start $stereo_start | sort -n | head -n 1)
fi
[ -n "$rec_start" ] || die "no start time: no manifest start_time_ns and no sidecar"
audio_start=${audio_start:-$rec_start}
camera_start=${camera_start:-$rec_start}
stereo_start=${stereo_start:-$rec_start}
duration_s=$(mf duration_s "")
if [ -z "$duration_s" ]; then
  duration_s=$(python3 -c "import sys, wave; w = wave.open(sys.argv[1]); print(w.getnframes() / w.getframerate())" "$audio" 2>/dev/null || echo 60)
fi

events_jsonl=$motor_log
case $motor_log in
  *.siglog)
    events_jsonl=$out/recorded.jsonl
    "$bin/sig-bag" convert "$motor_log" "$events_jsonl" >"$out/logs/convert-recorded.log" 2>&1 ||
      die "sig-bag convert failed: $out/logs/convert-recorded.log"
    ;;
esac
lead_s=${SIGTRACK_REPLAY_LEAD_S:-15}
python3 "$root/scripts/recording/manifest.py" motor-log "$events_jsonl" "$motor_node" \
  "$rec_start" "$lead_s" "$out/motor-replay.jsonl"

# ---------------------------------------------------------------- the nodes
trap 'cleanup' EXIT
trap 'echo "replay: interrupted" >&2; exit 130' INT TERM
sensors=(sound face speaker)
[ -n "$stereo" ] && sensors+=(stereo)
check_ports_free bag association motor attention viewer "${sensors[@]}"
start_node association sig-association
await_log association
# JSON lines, flushed every 0.2 s: the script reads the replayed motor states while it runs.
start_node bag sig-bag record --out "$out/run.jsonl" \
  --from association attention motor "${sensors[@]}"
start_node attention sig-attention
start_node viewer sig-viewer --no-window --video "$out/viewer.mp4"
await_log attention
await_log viewer "subscribed to 'association'"
# The motor last: its start is the replay's time origin (see the header comment).
launch_ns=$(monotonic_ns)
start_node motor sig-motor --backend replay --replay-log "$out/motor-replay.jsonl" \
  --motor.replay.node "$motor_node"
# The backend's start is the moment its "replay of" line was logged (spdlog's wall-clock stamp,
# 1 ms; reading the short motor log before it takes a few ms more), moved to the monotonic clock.
# The stamp, not the moment this script sees the line: starting a poller on loaded cores can take
# a second.
motor_t0_ns=$(python3 - "$out/logs/motor.log" "${pids[motor]}" <<'PY'
import datetime, os, re, sys, time
path, pid = sys.argv[1], int(sys.argv[2])
stamp = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}) .*\breplay of\b")
deadline = time.monotonic() + 30
while time.monotonic() < deadline:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = stamp.match(line)
                if m:
                    wall = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f")
                    wall_ns = round(wall.timestamp() * 1e3) * 1_000_000  # local time, as spdlog
                    print(wall_ns - (time.time_ns() - time.monotonic_ns()))
                    sys.exit(0)
    except FileNotFoundError:
        pass
    try:
        os.kill(pid, 0)
    except OSError:
        sys.exit(1)
    time.sleep(0.01)
sys.exit(1)
PY
) || die "sig-motor did not start its replay (log: $out/logs/motor.log)"
echo "replay: sig-motor replays $(grep -o 'replay of.*' "$out/logs/motor.log" | head -n 1)"
# Exactly: the time code of the replayed motor states as sig-bag records them (manifest.py).
if read -r coded_t0_ns coded_n coded_bracket_ns < <(python3 "$root/scripts/recording/manifest.py" \
  motor-t0 "$out/run.jsonl" "$out/motor-replay.jsonl" "$(python3 -c "print($lead_s - 4)")"); then
  echo "replay: its start from the time code of $coded_n states: ±$((coded_bracket_ns / 2000)) us," \
    "$(((motor_t0_ns - coded_t0_ns) / 1000)) us before its log line's stamp"
  motor_t0_ns=$coded_t0_ns
else
  echo "replay: warning: no time-coded motor state recorded; its start from its log line's stamp"
fi
start_ns=$(python3 -c "print($motor_t0_ns + int($lead_s * 1e9))")
echo "replay: its replay started $(((motor_t0_ns - launch_ns) / 1000000)) ms after launching it;" \
  "the sensors start at monotonic $start_ns ns"
echo "$start_ns" >"$out/start_time_ns"
offset() { echo $(($1 - rec_start + start_ns)); }
replay=(--pace realtime)
start_node sound sig-sound --input "file:$audio" "${replay[@]}" --start-time-ns "$(offset "$audio_start")"
start_node speaker sig-speaker --input "file:$audio" "${replay[@]}" \
  --start-time-ns "$(offset "$audio_start")" --db "$speaker_db"
start_node face sig-face --input "file:$camera" "${replay[@]}" \
  --start-time-ns "$(offset "$camera_start")" --db "$face_db" \
  --face.detection.yunet.small_face_tiles false
[ -n "$stereo" ] && start_node stereo sig-stereo --input "pair:$stereo" "${replay[@]}" \
  --start-time-ns "$(offset "$stereo_start")"
for n in "${sensors[@]}"; do await_log "$n" "info input "; done
for n in association attention motor; do await_log bag "subscribed to '$n'"; done
now_ns=$(monotonic_ns)
if [ "$now_ns" -lt "$start_ns" ]; then
  echo "replay: all nodes up $(((start_ns - now_ns) / 1000000)) ms before the replay's start"
else
  echo "replay: warning: the nodes were up only $(((now_ns - start_ns) / 1000000)) ms after the" \
    "start (raise SIGTRACK_REPLAY_LEAD_S)"
fi

await_sensors_end "$(python3 -c "print(int($duration_s + $lead_s + 60))")" \
  "${sensors[@]}" -- bag association attention viewer
sleep_until_after "$start_ns" "$(python3 -c "print($duration_s + $(association_delay_ms) / 1000 + 0.5)")"
check_alive bag association attention viewer
cleanup
trap - EXIT INT TERM
echo "replay: all nodes stopped"

# ---------------------------------------------------------------- scores and comparison
score_args=()
if [ -n "$truth" ]; then
  python3 scripts/demo/report.py scene-time "$out/run.jsonl" "$start_ns" "$out/snapshots-scene.jsonl"
  "$bin/sig-score" --truth "$truth" --events "$out/snapshots-scene.jsonl" --kind streams \
    --json "$out/score-streams.json" >"$out/score-streams.txt" 2>"$out/logs/score.log" ||
    die "sig-score failed: $out/logs/score.log"
  [ -f "$dir/score-streams.json" ] &&
    score_args=(--recorded-score "$dir/score-streams.json" --replayed-score "$out/score-streams.json")
  t_end=$(date +%s.%N)
  python3 scripts/demo/report.py report --log "$out/run.jsonl" --start-ns "$start_ns" \
    --duration-s "$duration_s" --scene "$(mf source "")" --deployment "$deployment" \
    --score "$out/score-streams.txt" --truth "$truth" --delay-ms "$(association_delay_ms)" \
    --note "replay of $dir: the sensors on its files at recorded pace, sig-motor on its motor states (replay backend), so not closed loop" --out-dir "$out" \
    --wall-s "$(python3 -c "print(round($t_end - $t_begin, 1))")" >"$out/report.md" || true
fi
recorded_jsonl=$dir/run.jsonl
[ -f "$recorded_jsonl" ] || recorded_jsonl=$events_jsonl
python3 scripts/recording/compare.py --recorded "$recorded_jsonl" --recorded-start-ns "$rec_start" \
  --replayed "$out/run.jsonl" --replayed-start-ns "$start_ns" --duration-s "$duration_s" \
  "${score_args[@]}" --json "$out/comparison.json" >"$out/comparison.md"
t_end=$(date +%s.%N)
echo
cat "$out/comparison.md"
if [ -f "$out/score-streams.txt" ]; then
  echo
  echo "Replayed run's scores (sig-score --kind streams, $out/score-streams.txt):"
  grep -E "MOTA|IDF1 |ID switches|azimuth \|err\| mean" "$out/score-streams.txt" | sed 's/^/  /'
fi
echo
echo "replay: $out in $(python3 -c "print(round($t_end - $t_begin, 1))") s"

#!/usr/bin/env bash
# The demo (issue 11): all eight nodes on the bundled default scene, closed loop, over real TCP on
# loopback. Sets up, builds what it needs, lists the executables, prepares the face and speaker
# databases (cached in out/cache/), then runs
#   sig-bag record  (every topic)        sig-association (time master, streams)
#   sig-motor       (sim backend)        sig-attention   (focus of attention -> motor commands)
#   sig-viewer      (headless: video + PNGs)
#   sig-sound, sig-face, sig-speaker, sig-stereo on `--input sim:SCENE`: the live simulator renders
#     the scene as it goes with the body yaw from sig-motor's states, all from one --start-time-ns
# for the scene's length (20 s), stops everything, and writes a report (tracking scores against
# the truth seen from the body as it turned, the focus-of-attention timeline, end-to-end latency)
# into out/demo/report.md and prints it.
#
#   scripts/demo.sh [--scene SCENE.yaml]    another bundled scene (config/scenes/) or your own:
#                                           its people are enrolled on the material it never uses
#
# Environment: SIGTRACK_BUILD_DIR (default build), SIGTRACK_DEMO_SCENE (default the paper-2 scene),
# SIGTRACK_DEMO_DEPLOYMENT (default config/deployment.yaml), SIGTRACK_DEMO_BIN (use the
# executables of this folder and build nothing), SIGTRACK_DEMO_SKIP_SETUP=1 (no apt step),
# SIGTRACK_DEMO_DELAY_MS (association's processing delay, default 400), SIGTRACK_DEMO_LEAD_S,
# SIGTRACK_DEMO_STEREO_FPS, SIGTRACK_CACHE_DIR (default out/cache), SIGTRACK_DEMO_OUT (default
# out/demo).
# Output: out/demo/ (viewer video + PNGs, run.siglog + run.jsonl, logs/, report.md).
set -euo pipefail
scene_arg=${SIGTRACK_DEMO_SCENE:-}
while [ $# -gt 0 ]; do
  case $1 in
    --scene)
      [ $# -ge 2 ] || { echo "demo: --scene needs a scene file" >&2; exit 2; }
      scene_arg=$(realpath "$2")  # relative to the caller's folder, before the cd below
      shift 2 ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.."
root=$(pwd)
t_begin=$(date +%s.%N)

build=${SIGTRACK_BUILD_DIR:-build}
scene=$(realpath "${scene_arg:-config/scenes/paper2-two-speakers.yaml}")
[ -f "$scene" ] || { echo "demo: no scene file $scene" >&2; exit 2; }
deployment=$(realpath "${SIGTRACK_DEMO_DEPLOYMENT:-config/deployment.yaml}")
export SIGTRACK_CONFIG_DIR=${SIGTRACK_CONFIG_DIR:-$root/config}
if [ -z "${SIG_DATA_DIR:-}" ] && [ -d ../shared ]; then
  SIG_DATA_DIR=$(realpath ../shared)
fi
export SIG_DATA_DIR=${SIG_DATA_DIR:-}

die() {
  echo "demo: $*" >&2
  exit 1
}

if [ -z "${SIGTRACK_DEMO_SKIP_SETUP:-}" ]; then bash scripts/setup.sh; fi
# shellcheck source=scripts/lib/executables.sh
source "$root/scripts/lib/executables.sh"
find_executables "${SIGTRACK_DEMO_BIN:-}" "$build"

echo
echo "== executables ($bin)"
for t in "${targets[@]}"; do
  printf '  %-16s %s\n' "$t" "$("$bin/$t" --help 2>&1 | head -n 1 | cut -c1-100)"
done

out=${SIGTRACK_DEMO_OUT:-out/demo}
rm -rf "$out"
mkdir -p "$out/logs" "$out/png"

# ---------------------------------------------------------------- prerequisites (cached)
# shellcheck source=scripts/lib/prereqs.sh
source "$root/scripts/lib/prereqs.sh"
echo
echo "== prerequisites (cached in $cache/)"
# The scene's people enrolled on material the scene never shows or plays (scripts/lib/prereqs.sh;
# for the paper-2 scene: mr_a = ORL s5 1..5 and Carlo's first 300 s, mr_b = ORL s12 1..5 and
# Allison's, the background model on June, IvrvoiceRU and Menardi). Kept while the scene and the
# face and speaker configs are unchanged.
prepare_databases "$scene"
echo "  face database $faces, speaker database $speakers: $(cut -f1 <<<"$people" | tr '\n' ' ')"
duration_s=$(sed -n 's/^duration_s: *\([0-9.]*\).*/\1/p' "$scene")
[ -n "$duration_s" ] || die "$scene: no duration_s"

# ---------------------------------------------------------------- the nodes
# shellcheck source=scripts/lib/nodes.sh
source "$root/scripts/lib/nodes.sh"
trap 'cleanup' EXIT
trap 'echo "demo: interrupted" >&2; exit 130' INT TERM
check_ports_free bag association motor attention viewer sound face speaker stereo

echo
echo "== the nodes ($(basename "$deployment"), loopback TCP): logs in $out/logs/"
# One start time for the sensors on the shared (monotonic) clock, far enough ahead for every node
# to start, load its models and connect (all start in parallel, in dependency order: the time
# master first, the recorder, the consumers, then the sensors).
lead_s=${SIGTRACK_DEMO_LEAD_S:-15}
start_ns=$(python3 -c "import time; print(time.monotonic_ns() + int($lead_s * 1e9))")
echo "$start_ns" >"$out/start_time_ns"
# The processing delay must cover the slowest sensor's latency (issue 8): sig-speaker's events
# reach association up to ~260 ms after capture on 2 busy cores (its 200 ms decision cycle on a
# sliding window), past the papers' 200 ms for their LAN; 400 ms leaves a margin for load.
delay_ms=${SIGTRACK_DEMO_DELAY_MS:-400}
start_node association sig-association --association.delay_ms "$delay_ms"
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
demo_note+=" sig-association --association.delay_ms $delay_ms;"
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
await_sensors_end "$(python3 -c "print(int($duration_s + $lead_s + 60))")" \
  sound face speaker stereo -- bag association motor attention viewer
echo "  the sensors reached the end of the scene"
# Association publishes a moment once its delay has passed and the recorder flushes every 0.2 s:
# wait until the scene's end is older than both (the time is the condition here).
sleep_until_after "$start_ns" "$(python3 -c "print($duration_s + $delay_ms / 1000 + 0.5)")"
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
  --score "$out/score-streams.txt" --truth "$out/truth-closed-loop.jsonl" --delay-ms "$delay_ms" \
  --note "$demo_note" --out-dir "$out" \
  --wall-s "$(python3 -c "print(round($t_end - $t_begin, 1))")" >"$out/report.md"
echo
cat "$out/report.md"

#!/usr/bin/env bash
# The main job. Until the nodes exist (issues 3-11) it sets up, builds everything, lists what is
# there, and runs a short loopback round trip over real TCP: sig-probe publishes events as the
# "sound" node, sig-bag records them, and the recording is summarised and printed as JSON lines.
# Then it renders the bundled default scene (sig-scene) and scores its event-level sound events
# against the scene's truth (sig-score), runs sig-sound in batch mode on the scene's microphone
# signals and scores its sound events the same way.
# Output: out/demo/ (run.siglog, run.jsonl, scene/, logs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)"

echo
echo "== executables (build/bin)"
for exe in build/bin/*; do
  [ -x "$exe" ] || continue
  printf '  %-12s %s\n' "$(basename "$exe")" "$("$exe" --help 2>&1 | head -n 1)"
done

out=out/demo
rm -rf "$out"
mkdir -p "$out"
port=${DEMO_PORT:-7101}  # the sound node's port in config/deployment.yaml
echo
echo "== loopback round trip: sig-probe (as 'sound') -> sig-bag record -> $out/run.siglog"
build/bin/sig-bag record --endpoint 127.0.0.1:$port --out "$out/run.siglog" --topics sound \
  2>"$out/record.log" >"$out/record.out" &
rec=$!
build/bin/sig-probe --name sound publish --count 2000 --rate 1000 --linger 2 \
  2>"$out/publish.log" | sed 's/^/  publisher: /'
# The publisher has drained its queue; give the recorder its flush interval, then stop it cleanly.
for _ in $(seq 50); do
  n=$(build/bin/sig-bag info "$out/run.siglog" 2>/dev/null | sed -n 's/^events: //p')
  [ "${n:-0}" -ge 2000 ] && break
  sleep 0.1
done
kill -INT $rec
wait $rec
sed 's/^/  recorder: /' "$out/record.out"
build/bin/sig-bag info "$out/run.siglog" | sed 's/^/  /'
build/bin/sig-bag convert "$out/run.siglog" "$out/run.jsonl" 2>/dev/null
echo "  first event as JSON:"
head -n 1 "$out/run.jsonl" | cut -c1-300 | sed 's/^/    /'
echo
echo "== the bundled default scene (paper 2's two speakers): sig-scene render -> $out/scene"
build/bin/sig-scene render config/scenes/paper2-two-speakers.yaml --out "$out/scene" 2>"$out/scene.log" \
  | sed 's/^/  /'
ls "$out/scene" | sed 's/^/    /'
echo "  the simulated sound events scored against the scene's truth (sig-score --kind sound):"
build/bin/sig-score --truth "$out/scene/truth.jsonl" --events "$out/scene/events.siglog" --kind sound \
  --json "$out/scene/score-sound.json" 2>"$out/score.log" | sed 's/^/    /'
echo
echo "== sig-sound (batch mode) on the scene's microphones -> $out/scene/sound.jsonl"
build/bin/sig-sound --input "$out/scene/audio.wav" --motor-log "$out/scene/motor.jsonl" \
  --events-out "$out/scene/sound.jsonl" 2>"$out/sound.log"
tail -n 1 "$out/sound.log" | sed 's/^.*\] info /  /'
echo "  its sound events scored against the scene's truth (sig-score --kind sound):"
build/bin/sig-score --truth "$out/scene/truth.jsonl" --events "$out/scene/sound.jsonl" --kind sound \
  --json "$out/scene/score-sig-sound.json" 2>>"$out/score.log" | sed 's/^/    /'
echo
echo "Logs and recordings are in $out/. The full demo (all eight nodes on the bundled scene) comes"
echo "with the system issue; see README.md, 'Where the project stands'."

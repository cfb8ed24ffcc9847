#!/usr/bin/env bash
# End-to-end latency benchmark (issue 11, "Numbers for the note"): the demo's closed loop on the
# paper-2 scene (scripts/demo.sh: all eight nodes over TCP), once per (added link delay,
# association delay), each run inside a network namespace of its own. The added delay is on the
# links from the sensor host to the core host, the paper's layout: every connection to a sensor
# node's port (sound, face, speaker, stereo: the events association, the recorder and the viewer
# receive) passes a userspace relay that delays each direction by the given one-way delay
# (faults_delay_relay; this kernel has no netem), redirected by nftables in that namespace. The
# sensors' own subscription to the motor states is not delayed.
#
# Prints per run: sensor capture -> motor command p50/p99 (the capture time of the newest event of
# the focused stream, and of any stream, in the snapshot the command answered: the demo report's
# two rows), sound capture -> event at the recorder, and the run's tracking scores (MOTA, IDF1),
# so that the smallest association delay that keeps the scores can be read off. Asserts nothing.
#
#   bash scripts/bench.sh latency
#   LATENCY_LINKS_MS="0 20" LATENCY_DELAYS_MS="200 400" bash scripts/bench/latency.sh
#
# Needs root (ip netns, nft), the demo's data, and a build with every node and
# tests/faults/faults_delay_relay (BUILD_DIR, default build). The association delay of a run with
# an added link delay L is the given one plus L (it "must cover the slowest sensor's latency plus
# the network's delay and jitter", config/association.yaml).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
build=${BUILD_DIR:-build}
links=${LATENCY_LINKS_MS:-0 20}
delays=${LATENCY_DELAYS_MS:-400}
out_root=${LATENCY_OUT:-out/bench-latency}

die() {
  echo "latency: $*" >&2
  exit 1
}
[ "$(id -u)" -eq 0 ] || die "needs root (ip netns, nft)"
command -v nft >/dev/null || die "needs nftables (scripts/setup.sh installs it)"
# shellcheck source=scripts/lib/executables.sh
source "$root/scripts/lib/executables.sh"
find_executables "" "$build" --quiet
relay=$root/$build/tests/faults/faults_delay_relay
if [ ! -x "$relay" ]; then
  cmake --build "$build" --target faults_delay_relay -j "$(nproc)" >/dev/null ||
    die "cannot build faults_delay_relay in $build"
fi

deployment=$root/config/deployment.yaml
sensor_ports=$(for n in sound face speaker stereo; do
  python3 scripts/demo/deployment_port.py "$deployment" "$n"
done | tr '\n' ',' | sed 's/,$//')
[ -n "$sensor_ports" ] || die "no sensor ports in $deployment"
relay_port=7999

ns=""
relay_pid=""
cleanup() {
  [ -z "$relay_pid" ] || kill "$relay_pid" 2>/dev/null || true
  [ -z "$ns" ] || ip netns del "$ns" 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$out_root"
printf '%-8s %-9s | %-22s | %-22s | %-15s | %-6s %-5s\n' "link ms" "assoc ms" \
  "capture->cmd focus p50/p99" "capture->cmd any p50/p99" "sound p50/p99" "MOTA" "IDF1"
for link in $links; do
  for base in $delays; do
    delay=$((base + link))
    ns=sigbench-$$-$link-$base
    ip netns add "$ns"
    ip -n "$ns" link set lo up
    if [ "$link" -gt 0 ]; then
      ip netns exec "$ns" "$relay" --port "$relay_port" --delay-ms "$link" --jitter-ms 0 --mark 1 \
        2>"$out_root/relay-$link-$base.log" &
      relay_pid=$!
      for _ in $(seq 50); do
        grep -q "listening on port" "$out_root/relay-$link-$base.log" && break
        sleep 0.1 # polled: the relay says when it listens
      done
      grep -q "listening on port" "$out_root/relay-$link-$base.log" ||
        die "the relay did not start: $out_root/relay-$link-$base.log"
      ip netns exec "$ns" nft -f - <<EOF
table ip bench {
  chain out {
    type nat hook output priority -100;
    meta mark 0x1 return
    tcp dport { $sensor_ports } redirect to :$relay_port
  }
}
EOF
    fi
    out=$out_root/link${link}ms-delay${delay}ms
    if ! ip netns exec "$ns" env SIGTRACK_DEMO_BIN="$bin" SIGTRACK_DEMO_SKIP_SETUP=1 \
      SIGTRACK_DEMO_OUT="$out" SIGTRACK_DEMO_DELAY_MS="$delay" \
      bash scripts/demo.sh >"$out_root/demo-$link-$base.log" 2>&1; then
      echo "  the demo failed (link $link ms, delay $delay ms): $out_root/demo-$link-$base.log"
    else
      python3 - "$out/report.md" "$out/score-streams.json" "$link" "$delay" <<'PY'
import json, sys
report, score, link, delay = sys.argv[1:]
rows = [l for l in open(report) if l.startswith("| ")]
def pct(prefix, nth=0):
    hits = [r for r in rows if r.startswith("| " + prefix)]
    if len(hits) <= nth:
        return "-"
    cells = [c.strip() for c in hits[nth].strip().strip("|").split("|")]
    return f"{cells[2]} / {cells[4]}"  # p50 / p99
s = json.load(open(score))
print(f"{link:<8} {delay:<9} | {pct('sensor capture → motor command', 0):<22} | "
      f"{pct('sensor capture → motor command', 1):<22} | {pct('sound: capture'):<15} | "
      f"{s['clear_mot']['mota']:<6.2f} {s['identity']['idf1']:<5.2f}")
PY
    fi
    [ -z "$relay_pid" ] || { kill "$relay_pid" 2>/dev/null || true; wait "$relay_pid" 2>/dev/null || true; }
    relay_pid=""
    ip netns del "$ns"
    ns=""
  done
done
echo "(outputs and each run's report.md in $out_root/)"

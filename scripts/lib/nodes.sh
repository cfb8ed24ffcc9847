# Shared by scripts/demo.sh, scripts/record.sh and scripts/replay.sh (sourced, not run): starting,
# awaiting and stopping the nodes. The caller sets: root (the source tree), bin (the executables),
# out (the output folder, with logs/ in it), deployment (the deployment file) and defines die().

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

monotonic_ns() { python3 -c "import time; print(time.monotonic_ns())"; }

port_of() {  # the node's port in the deployment file (flow or block style)
  python3 "$root/scripts/demo/deployment_port.py" "$deployment" "$1"
}

listening() {  # listening PORT: a socket listens on the port here (ss; else a test connection)
  if command -v ss >/dev/null; then
    [ -n "$(ss -Hltn "sport = :$1" 2>/dev/null)" ]
  else
    (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
  fi
}
check_ports_free() {  # check_ports_free NODE...
  local n p
  for n in "$@"; do
    p=$(port_of "$n")
    if listening "$p"; then
      die "port $p (node $n) is in use: stop what listens there or give another deployment"
    fi
  done
}

start_node() {  # start_node NAME PROGRAM ARGS...
  local name=$1 prog=$2
  shift 2
  "$bin/$prog" --deployment "$deployment" --name "$name" "$@" \
    >"$out/logs/$name.out" 2>"$out/logs/$name.log" &
  pids[$name]=$!
  order=("$name" "${order[@]}")  # stopped in reverse start order
}

# Waits until the node's log has a line matching PATTERN (default: it publishes), or fails at
# once if the node died.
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

how_ended() {  # how_ended STATUS
  if [ "$1" -gt 128 ]; then
    echo "was killed by signal $(kill -l $(($1 - 128)))"
  else
    echo "exited with status $1"
  fi
}

check_alive() {  # check_alive NODE...: fails if one has ended
  local n rc
  for n in "$@"; do
    if ! kill -0 "${pids[$n]}" 2>/dev/null; then
      wait "${pids[$n]}" && rc=0 || rc=$?
      tail -n 5 "$out/logs/$n.log" >&2
      die "node $n $(how_ended "$rc") during the run (log: $out/logs/$n.log)"
    fi
  done
}

# Runs until every sensor has ended (end of its input), failing if one failed or another node
# ended; gives up after LIMIT_S.
await_sensors_end() {  # await_sensors_end LIMIT_S SENSOR... -- OTHER...
  local limit_s=$1 t0=$SECONDS left n rc
  shift
  local sensors=() others=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do sensors+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  others=("$@")
  declare -A done_=()
  while :; do
    left=0
    for n in "${sensors[@]}"; do
      [ -n "${done_[$n]:-}" ] && continue
      if kill -0 "${pids[$n]}" 2>/dev/null; then
        left=1
      else
        wait "${pids[$n]}" && rc=0 || rc=$?
        [ "$rc" -eq 0 ] || {
          tail -n 5 "$out/logs/$n.log" >&2
          die "node $n $(how_ended "$rc") before the end of its input (log: $out/logs/$n.log)"
        }
        done_[$n]=1
      fi
    done
    [ ${#others[@]} -eq 0 ] || check_alive "${others[@]}"
    [ "$left" -eq 0 ] && break
    [ $((SECONDS - t0)) -lt "$limit_s" ] || die "the sensors did not finish within $limit_s s"
    sleep 0.2
  done
}

# Sleeps until monotonic time START_NS + SECONDS s (association's delay and the recorder's flush
# after the end of the input: the time is the condition here).
sleep_until_after() {  # sleep_until_after START_NS SECONDS
  python3 - "$1" "$2" <<'PY'
import sys, time
until = int(sys.argv[1]) + int(float(sys.argv[2]) * 1e9)
time.sleep(max(0, (until - time.monotonic_ns()) / 1e9))
PY
}

association_delay_ms() {
  local d
  d=$(sed -n 's/^ *delay_ms: *\([0-9.]*\).*/\1/p' "$SIGTRACK_CONFIG_DIR/association.yaml" | head -n 1)
  echo "${d:-200}"
}

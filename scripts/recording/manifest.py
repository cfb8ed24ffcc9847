#!/usr/bin/env python3
"""Reads a recording's manifest.yaml (scripts/record.sh) and prepares a replay, standard library.

  manifest.py get MANIFEST KEY [DEFAULT]
      Prints the value of KEY (lists one item a line); DEFAULT, or an error, when it is missing.
  manifest.py sidecar-start MEDIA
      Prints start_time_ns of MEDIA's .time.yaml sidecar (sources/recording_time.hpp).
  manifest.py motor-log EVENTS.jsonl NODE START_NS LEAD_S OUT.jsonl
      Writes the MotorState events of NODE for sig-motor's replay backend, starting LEAD_S before
      START_NS with a state at exactly START_NS - LEAD_S (the backend ties its first state to the
      moment it starts; the replay script starts the sensors LEAD_S after that moment). The body
      is at rest before the sensors' start; over that lead the states are replaced by a time code:
      copies of the resting state every CODE_STEP_MS whose pwm_duty is (k + 1) * 1e-5 for the
      k-th, so that a replayed state tells which recorded time the backend was at (pwm_duty is
      not read in MOTOR_REPLAY mode: the body is not driven).
  manifest.py motor-t0 RUN.jsonl OUT_OF_MOTOR_LOG.jsonl [WAIT_S]
      Waits (up to WAIT_S) for replayed motor states carrying the time code in RUN.jsonl (sig-bag
      writing it) and prints the monotonic time at which the backend started.

The manifest is flat: `key: value  # comment`, each value a JSON scalar or list.
"""
import json
import math
import sys
import time

CODE_STEP_MS = 2.0  # the time code's resolution
CODE_MARGIN_S = 0.5  # the code ends this long before the sensors' start: recorded states then


def load(path):
    out = {}
    dec = json.JSONDecoder()
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            key, sep, rest = s.partition(":")
            if not sep:
                raise SystemExit(f"{path}:{n}: expected 'key: value'")
            try:
                value, _ = dec.raw_decode(rest.strip())
            except json.JSONDecodeError as e:
                raise SystemExit(f"{path}:{n}: {key}: the value is not a JSON scalar/list ({e})")
            out[key.strip()] = value
    return out


def get(args):
    m = load(args[0])
    if args[1] not in m:
        if len(args) > 2:
            print(args[2])
            return
        raise SystemExit(f"{args[0]}: no key '{args[1]}'")
    v = m[args[1]]
    for item in v if isinstance(v, list) else [v]:
        print(item)


def sidecar_start(args):
    path = args[0] + ".time.yaml"
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("start_time_ns:"):
                print(int(line.split(":", 1)[1].split("#")[0]))
                return
    raise SystemExit(f"{path}: no start_time_ns")


def motor_log(args):
    events, node, start, lead_s, out_path = args[0], args[1], int(args[2]), float(args[3]), args[4]
    states = []
    with open(events, encoding="utf-8") as f:
        for line in f:
            if '"motor_state"' not in line:
                continue
            rec = json.loads(line)
            m = rec.get("motor_state")
            if m is None or m["header"].get("node") != node or m.get("mode") == "MOTOR_ERROR":
                continue
            states.append((int(m["header"]["capture_time_ns"]), rec))
    if not states:
        raise SystemExit(f"{events}: no motor states of node '{node}'")
    states.sort(key=lambda s: s[0])
    first = start - int(lead_s * 1e9)
    kept = [s for s in states if s[0] > first]
    before = [s for s in states if s[0] <= first]
    # The state holding at `first` (the earliest one if the recording starts later: the body has
    # not moved before the sensors' start).
    rest = (before[-1] if before else states[0])[1]
    code_end = start - int(CODE_MARGIN_S * 1e9)
    step = int(CODE_STEP_MS * 1e6)
    code = []
    for k, t in enumerate(range(first, code_end, step)):
        rec = json.loads(json.dumps(rest))
        m = rec["motor_state"]
        m["header"]["capture_time_ns"] = m["header"]["local_capture_time_ns"] = str(t)
        m["velocity_deg_s"] = 0.0
        m["pwm_duty"] = (k + 1) * 1e-5
        code.append(rec)
    with open(out_path, "w", encoding="utf-8") as f:
        for rec in code + [r for t, r in kept if t >= code_end]:
            f.write(json.dumps(rec, separators=(",", ":")) + "\n")
    with open(out_path + ".code.json", "w", encoding="utf-8") as f:
        json.dump({"first_ns": first, "step_ns": step, "codes": len(code)}, f)


def motor_t0(args):
    """The backend's start: a state published at c carrying code k was computed at a recorded
    time in [first + k step, first + (k + 1) step), i.e. the start lies in
    (c - (k + 1) step, c - k step]; the bounds of every such state are intersected."""
    run, log = args[0], args[1]
    wait_s = float(args[2]) if len(args) > 2 else 10.0
    with open(log + ".code.json", encoding="utf-8") as f:
        code = json.load(f)
    first, step, n = code["first_ns"], code["step_ns"], code["codes"]
    lo, hi, seen = -math.inf, math.inf, 0
    deadline = time.monotonic() + wait_s
    offset = 0
    while time.monotonic() < deadline:
        try:
            with open(run, encoding="utf-8") as f:
                f.seek(offset)
                for line in f:
                    if not line.endswith("\n"):
                        break
                    offset += len(line.encode("utf-8"))
                    if '"MOTOR_REPLAY"' not in line:
                        continue
                    m = json.loads(line)["motor_state"]
                    k = round(float(m.get("pwm_duty", 0)) * 1e5) - 1
                    if not 0 <= k < n - 1:
                        continue
                    c = int(m["header"]["capture_time_ns"])
                    lo, hi = max(lo, c - (k + 1) * step), min(hi, c - k * step)
                    seen += 1
        except FileNotFoundError:
            pass
        if seen >= 5:
            break
        time.sleep(0.05)
    if seen == 0:
        raise SystemExit(f"{run}: no time-coded motor state within {wait_s:g} s")
    print((lo + hi) // 2, seen, hi - lo)  # the start, the states used, the bracket (ns)


def main():
    cmds = {"get": get, "sidecar-start": sidecar_start, "motor-log": motor_log,
            "motor-t0": motor_t0}
    if len(sys.argv) < 2 or sys.argv[1] not in cmds:
        raise SystemExit(__doc__)
    cmds[sys.argv[1]](sys.argv[2:])


if __name__ == "__main__":
    main()

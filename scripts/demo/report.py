#!/usr/bin/env python3
"""The demo's report (scripts/demo.sh), standard library only.

  report.py scene-time RUN.jsonl START_NS OUT.jsonl
      The run's stream snapshots with their capture times moved to scene time (capture time minus
      the sensors' common --start-time-ns), for `sig-score --kind streams` against the truth.
  report.py report --log RUN.jsonl --start-ns N --duration-s S --score SCORE.txt ...
      Prints the report (Markdown): tracking scores, the focus-of-attention timeline from
      sig-attention's motor commands, end-to-end latency percentiles.

Times: every header.capture_time_ns is in the shared (master) time base; arrival_time_ns is the
recorder's monotonic clock. On one machine both are CLOCK_MONOTONIC (the master's clock is its
monotonic clock and every node's sync offset to it is ~0), so they can be subtracted.
"""
import argparse
import json
import math
import sys

EVENT_KEYS = ("sound_event", "face_frame", "speaker_event", "stereo_frame", "motor_state",
              "motor_command", "stream_snapshot", "node_status")


def records(path):
    """(arrival_ns, kind, message) for each line of a sig-bag .jsonl log."""
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            rec = json.loads(line)
            for key in EVENT_KEYS:
                if key in rec:
                    yield int(rec.get("arrival_time_ns", 0)), key, rec[key], rec
                    break


def capture_ns(msg):
    return int(msg.get("header", {}).get("capture_time_ns", 0))


def scene_time(args):
    start = int(args[1])
    n = 0
    with open(args[2], "w", encoding="utf-8") as out:
        for arrival, kind, msg, rec in records(args[0]):
            if kind != "stream_snapshot":
                continue
            msg["header"]["capture_time_ns"] = str(capture_ns(msg) - start)
            for s in msg.get("streams", []):
                for k in ("start_time_ns", "last_event_time_ns"):
                    if k in s:
                        s[k] = str(int(s[k]) - start)
            rec["arrival_time_ns"] = str(arrival - start)
            out.write(json.dumps(rec, separators=(",", ":")) + "\n")
            n += 1
    if n == 0:
        raise SystemExit(f"{args[0]}: no stream snapshots were recorded (is sig-association up?)")


def percentile(values, p):
    """Nearest-rank percentile."""
    if not values:
        return float("nan")
    v = sorted(values)
    return v[max(0, min(len(v) - 1, math.ceil(p / 100 * len(v)) - 1))]


def latency_row(name, values_ms):
    if not values_ms:
        return f"| {name} | 0 | – | – | – | – |"
    return (f"| {name} | {len(values_ms)} | {percentile(values_ms, 50):.1f} | "
            f"{percentile(values_ms, 90):.1f} | {percentile(values_ms, 99):.1f} | "
            f"{max(values_ms):.1f} |")


def short_enum(value, prefix):
    value = str(value or "")
    return value[len(prefix):].lower() if value.startswith(prefix) else value.lower()


def load_truth(path):
    frames = []
    if not path:
        return frames
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.strip():
                frames.append(json.loads(line))
    return frames


def nearest_person(truth, t_s, azimuth_deg, gate_deg=15.0):
    """The truth person nearest in world azimuth at scene time t_s (within the gate), or '?'."""
    if not truth:
        return "?"
    frame = min(truth, key=lambda f: abs(f["t_s"] - t_s)) if len(truth) < 50 else truth[
        max(0, min(len(truth) - 1, round(t_s / ((truth[-1]["t_s"] - truth[0]["t_s"]) /
                                                 max(1, len(truth) - 1)))))]
    best, best_d = "?", gate_deg
    for p in frame.get("people", []):
        d = abs((azimuth_deg - p["world_azimuth_deg"] + 180) % 360 - 180)
        if d <= best_d:
            best, best_d = p["name"], d
    return best


def stream_label(stream):
    kind = short_enum(stream.get("kind"), "STREAM_")
    labels = stream.get("labels", [])
    if labels:
        top = max(labels, key=lambda l: l.get("probability", 0))
        name = top.get("id") or top.get("name") or top.get("label") or ""
        if name:
            return f"{kind} '{name}'"
    return kind


def report(a):
    start = a.start_ns
    truth = load_truth(a.truth)
    by_kind = {}
    snapshots = []  # (arrival, {id: stream}, msg)
    commands = []   # (arrival, msg)
    for arrival, kind, msg, _ in records(a.log):
        by_kind[kind] = by_kind.get(kind, 0) + 1
        if kind == "stream_snapshot":
            snapshots.append((arrival, {int(s["id"]): s for s in msg.get("streams", [])}, msg))
        elif kind == "motor_command":
            commands.append((arrival, msg))
        elif kind in ("sound_event", "face_frame", "speaker_event", "stereo_frame",
                      "motor_state"):
            c = capture_ns(msg)
            if c > 0:
                by_kind.setdefault("_lat_" + kind, []).append((arrival - c) / 1e6)
    snapshots.sort(key=lambda s: s[0])
    commands.sort(key=lambda c: c[0])

    out = []
    out.append("# sigtrack demo report")
    out.append("")
    out.append(f"Scene `{a.scene}` ({a.duration_s:g} s), closed loop, all eight nodes over TCP on "
               f"loopback (`{a.deployment}`); the sensors' scene time 0 = monotonic {start} ns. "
               f"Wall time of the whole demo: {a.wall_s} s.")
    if a.note:
        out.append("")
        out.append(a.note[0].upper() + a.note[1:] + ".")
    out.append("")
    out.append("Recorded events: " + ", ".join(
        f"{k} {v}" for k, v in sorted(by_kind.items()) if not k.startswith("_")) + ".")
    out.append("")

    # ------------------------------------------------------------ scores
    out.append("## Tracking scores (sig-score --kind streams, snapshots vs the scene's truth)")
    out.append("")
    out.append("```")
    with open(a.score, encoding="utf-8") as f:
        out.append(f.read().rstrip())
    out.append("```")
    out.append("The truth's people are at their scripted positions (world frame); what is in "
               "view follows the body as it turned in this run (`sig-scene truth --motor-log`: "
               "the recorded motor states), not the scene's scripted yaw.")
    out.append("")

    # ------------------------------------------------------------ timeline
    out.append("## Focus of attention (sig-attention's motor commands)")
    out.append("")
    out.append("One row per change of focus or of the rule that decided it (scene time of the "
               "command; `person` = the truth person nearest the focus azimuth, 15° gate).")
    out.append("")
    out.append("| t (s) | focus | stream | class | azimuth (°) | target yaw (°) | rule | person |")
    out.append("|---:|---:|---|---|---:|---:|---|---|")
    last = None
    rows = 0
    changes = 0
    snap_i = 0
    latest_snapshot = None
    cmd_latency_ms = []
    cmd_newest_ms = []
    quiet_rules = {"keep", "keep_while_turning", "keep_association"}
    for arrival, cmd in commands:
        while snap_i < len(snapshots) and snapshots[snap_i][0] <= arrival:
            latest_snapshot = snapshots[snap_i]
            snap_i += 1
        focus = int(cmd.get("focus_stream_id", 0))
        rule = short_enum(cmd.get("rule"), "RULE_")
        stream = latest_snapshot[1].get(focus) if latest_snapshot and focus else None
        if stream is not None and int(stream.get("last_event_time_ns", 0)) > 0:
            cmd_latency_ms.append((arrival - int(stream["last_event_time_ns"])) / 1e6)
        if latest_snapshot and latest_snapshot[1]:
            newest = max(int(x.get("last_event_time_ns", 0)) for x in latest_snapshot[1].values())
            if newest > 0:
                cmd_newest_ms.append((arrival - newest) / 1e6)
        key = (focus, rule)
        if last is not None and (focus == last[0] and (rule == last[1] or rule in quiet_rules)):
            continue
        if last is None or focus != last[0]:
            changes += 1
        last = key
        t_s = (capture_ns(cmd) - start) / 1e9
        az = float(cmd.get("focus_azimuth_deg", 0))
        rows += 1
        if rows > 60:
            continue
        when = f"{t_s:.2f}" if t_s >= 0 else "before 0"
        out.append(
            f"| {when} | {focus or '–'} | {stream_label(stream) if stream else '–'} | "
            f"{short_enum(cmd.get('focus_class'), 'FOCUS_') or '–'} | "
            f"{az:.1f} | {float(cmd.get('target_yaw_deg', 0)):.1f} | {rule} | "
            f"{nearest_person(truth, t_s, az) if focus else '–'} |")
    if rows > 60:
        out.append(f"| … | {rows - 60} more rows | | | | | | |")
    out.append("")
    out.append(f"{len(commands)} motor commands, {changes} focus changes.")
    out.append("")

    # ------------------------------------------------------------ latency
    out.append("## End-to-end latency (ms)")
    out.append("")
    out.append("Shared time base: capture times are the master's clock, arrivals the recorder's "
               "monotonic clock; on loopback both are the same CLOCK_MONOTONIC.")
    out.append("")
    out.append("| measured | n | p50 | p90 | p99 | max |")
    out.append("|---|---:|---:|---:|---:|---:|")
    out.append(latency_row(
        "sensor capture → motor command at the recorder (capture time of the newest event of "
        "the focused stream, in the snapshot the command answered; includes association's "
        f"{a.delay_ms:g} ms delay; a stream between events makes it older)", cmd_latency_ms))
    out.append(latency_row(
        "sensor capture → motor command at the recorder (capture time of the newest event of "
        "any stream in that snapshot: the freshest evidence behind the command)", cmd_newest_ms))
    for kind, name in (("sound_event", "sound"), ("face_frame", "face"),
                       ("speaker_event", "speaker"), ("stereo_frame", "stereo"),
                       ("motor_state", "motor state")):
        out.append(latency_row(f"{name}: capture → event at the recorder",
                               by_kind.get("_lat_" + kind, [])))
    snap_lat = [(arr - capture_ns(m)) / 1e6 for arr, _, m in snapshots if capture_ns(m) > 0]
    out.append(latency_row("stream snapshot: its time → at the recorder", snap_lat))
    out.append("")
    out.append(f"Output folder: `{a.out_dir}/` (viewer.mp4, png/, run.siglog, run.jsonl, "
               "logs/, score-streams.json, report.md).")
    print("\n".join(out))


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "scene-time":
        if len(sys.argv) != 5:
            raise SystemExit("usage: report.py scene-time RUN.jsonl START_NS OUT.jsonl")
        scene_time(sys.argv[2:])
        return
    p = argparse.ArgumentParser(prog="report.py report")
    p.add_argument("cmd", choices=["report"])
    p.add_argument("--log", required=True)
    p.add_argument("--start-ns", type=int, required=True)
    p.add_argument("--duration-s", type=float, required=True)
    p.add_argument("--scene", default="")
    p.add_argument("--deployment", default="")
    p.add_argument("--score", required=True)
    p.add_argument("--truth", default="")
    p.add_argument("--delay-ms", type=float, default=200)
    p.add_argument("--out-dir", default="out/demo")
    p.add_argument("--wall-s", default="?")
    p.add_argument("--note", default="")
    report(p.parse_args())


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Compares a replayed run with the recorded run it replays (scripts/replay.sh), standard library.

  compare.py --recorded RUN.jsonl --recorded-start-ns N --replayed RUN.jsonl --replayed-start-ns M
             [--recorded-score S.json --replayed-score S.json] [--json OUT.json]

Both logs are sig-bag .jsonl. Times are compared in scene time (capture time minus the run's
sensor start): a replayed event stamped M + t is the recorded one stamped N + t.

  sensors      per topic: events in each run; recorded events with a replayed one of the same
               scene time (within --match-ms); for those, |azimuth difference| (sound events, the
               first face, the first stereo object) and, for speaker events, the same top name
  motor        the replayed body yaw against the recorded one at the same scene time, and the
               time shift that fits best (how well sig-motor's replay start met the sensors')
  association  snapshots at the same scene time (nearest, within half a cycle): active streams of the recorded one with an
               active stream of the same kind in the replayed one within --stream-gate-deg, and
               the focus stream's kind
  scores       sig-score figures of both runs, when both are given

Prints a Markdown table and writes every figure to --json.
"""
import argparse
import bisect
import json
import math
import statistics
import sys

SENSORS = (("sound_event", "sound"), ("face_frame", "face"), ("stereo_frame", "stereo"),
           ("speaker_event", "speaker"))


def read_log(path):
    """{kind: [(capture_ns, message)]} of a sig-bag .jsonl log."""
    out = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            rec = json.loads(line)
            for key, value in rec.items():
                if isinstance(value, dict) and "header" in value:
                    t = int(value["header"].get("capture_time_ns", 0))
                    out.setdefault(key, []).append((t, value, rec.get("source", "")))
                    break
    for v in out.values():
        v.sort(key=lambda x: x[0])
    return out


def azimuth_of(kind, msg):
    if kind == "sound_event":  # the best of the direction candidates (the localizer's grid)
        cands = msg.get("candidates", [])
        return float(cands[0].get("azimuth_deg", 0.0)) if cands else msg.get("azimuth_deg")
    if kind == "face_frame":
        faces = msg.get("faces", [])
        return faces[0].get("azimuth_deg", 0.0) if faces else None
    if kind == "stereo_frame":
        objs = msg.get("objects", [])
        return objs[0].get("azimuth_deg", 0.0) if objs else None
    return None


def count_of(kind, msg):
    return len(msg.get({"face_frame": "faces", "stereo_frame": "objects"}.get(kind, ""), []))


def top_name(msg):
    best = max(msg.get("speakers", []), key=lambda s: s.get("probability", 0), default=None)
    return "unknown" if msg.get("unknown") or best is None else best.get("name")


def stats(values):
    if not values:
        return {"n": 0}
    a = sorted(abs(v) for v in values)
    return {"n": len(a), "mean_abs": sum(a) / len(a), "median_abs": statistics.median(a),
            "p95_abs": a[min(len(a) - 1, int(math.ceil(0.95 * len(a))) - 1)], "max_abs": a[-1]}


def compare_sensors(rec, rep, start_rec, start_rep, match_ns):
    result = {}
    for kind, name in SENSORS:
        a = [(t - start_rec, m) for t, m, _ in rec.get(kind, []) if t >= start_rec]
        b = [(t - start_rep, m) for t, m, _ in rep.get(kind, []) if t >= start_rep]
        times_b = [t for t, _ in b]
        matched, daz, same_count, same_name = 0, [], 0, 0
        used = set()
        for t, m in a:
            i = bisect.bisect_left(times_b, t - match_ns)
            j = None
            while i < len(b) and times_b[i] <= t + match_ns:
                if i not in used:
                    j = i
                    break
                i += 1
            if j is None:
                continue
            used.add(j)
            matched += 1
            mb = b[j][1]
            za, zb = azimuth_of(kind, m), azimuth_of(kind, mb)
            if za is not None and zb is not None:
                daz.append(za - zb)
            if count_of(kind, m) == count_of(kind, mb):
                same_count += 1
            if kind == "speaker_event" and top_name(m) == top_name(mb):
                same_name += 1
        r = {"recorded": len(a), "replayed": len(b), "matched": matched,
             "matched_fraction": matched / len(a) if a else 1.0,
             "azimuth_diff_deg": stats(daz),
             "same_count_fraction": same_count / matched if matched else 1.0}
        if kind == "speaker_event":
            r["same_top_name_fraction"] = same_name / matched if matched else 1.0
        result[name] = r
    return result


def yaw_series(log, start, node="motor"):
    return [((t - start), m.get("body_yaw_deg", 0.0)) for t, m, src in log.get("motor_state", [])
            if src == node or m["header"].get("node") == node]


def interp(series, t, ts=None):
    ts = ts if ts is not None else [s[0] for s in series]
    i = bisect.bisect_left(ts, t)
    if i <= 0:
        return series[0][1]
    if i >= len(series):
        return series[-1][1]
    (t0, y0), (t1, y1) = series[i - 1], series[i]
    return y0 if t1 == t0 else y0 + (y1 - y0) * (t - t0) / (t1 - t0)


def compare_motor(rec, rep, start_rec, start_rep, duration_ns):
    a = yaw_series(rec, start_rec)
    b = [(t, y) for t, y in yaw_series(rep, start_rep) if 0 <= t <= duration_ns]
    if len(a) < 2 or not b:
        return {"n": 0}
    ta = [s[0] for s in a]
    diffs = [y - interp(a, t, ta) for t, y in b]
    # The shift of the replayed yaw that fits the recorded one best (5 ms steps, +-300 ms).
    best = min(range(-300, 301, 5),
               key=lambda ms: sum(abs(y - interp(a, t - ms * 1_000_000, ta)) for t, y in b))
    moving = [abs(interp(a, t + 1_000_000, ta) - interp(a, t - 1_000_000, ta)) * 500 for t, _ in b]
    return {"yaw_diff_deg": stats(diffs), "best_shift_ms": best,
            "max_recorded_speed_deg_s": max(moving) if moving else 0.0}


def active(snapshot):
    return [s for s in snapshot.get("streams", []) if s.get("state") == "STREAM_ACTIVE"]


def compare_association(rec, rep, start_rec, start_rep, gate_deg):
    a = sorted((t - start_rec, m) for t, m, _ in rec.get("stream_snapshot", []) if t >= start_rec)
    b = sorted((t - start_rep, m) for t, m, _ in rep.get("stream_snapshot", []) if t >= start_rep)
    # Snapshots come on association's own cycle, whose phase differs between the runs: a recorded
    # one is paired with the nearest replayed one within half a cycle.
    gaps = [y[0] - x[0] for x, y in zip(a, a[1:]) if y[0] > x[0]]
    half_ns = statistics.median(gaps) / 2 if gaps else 0
    times_b = [t for t, _ in b]
    pairs = []
    for t, m in a:
        i = bisect.bisect_left(times_b, t)
        near = [j for j in (i - 1, i) if 0 <= j < len(b) and abs(times_b[j] - t) <= half_ns]
        if near:
            pairs.append((m, b[min(near, key=lambda j: abs(times_b[j] - t))][1]))
    streams, matched, daz, focus_same = 0, 0, [], 0
    for ma, mb in pairs:
        sa, sb = active(ma), active(mb)
        for s in sa:
            streams += 1
            cands = [x for x in sb if x.get("kind") == s.get("kind")]
            if not cands:
                continue
            d = min((x.get("azimuth_deg", 0.0) - s.get("azimuth_deg", 0.0) for x in cands), key=abs)
            if abs(d) <= gate_deg:
                matched += 1
                daz.append(d)
        if focus_kind(ma) == focus_kind(mb):
            focus_same += 1
    def late(snaps):  # association's own count of events that came after its delay
        if not snaps:
            return {"events_processed": 0, "too_late_events": 0, "late_fraction": 0.0}
        last = snaps[-1][1]
        done, late_n = int(last.get("events_processed", 0)), int(last.get("too_late_events", 0))
        return {"events_processed": done, "too_late_events": late_n,
                "late_fraction": late_n / (done + late_n) if done + late_n else 0.0}

    return {"late_recorded": late(a), "late_replayed": late(b),
            "snapshots_recorded": len(a), "snapshots_replayed": len(b),
            "snapshots_common": len(pairs), "active_streams": streams,
            "matched_streams": matched,
            "matched_fraction": matched / streams if streams else 1.0,
            "azimuth_diff_deg": stats(daz),
            "same_focus_kind_fraction": focus_same / len(pairs) if pairs else 1.0}


def focus_kind(snapshot):
    fid = snapshot.get("focus_stream_id", "0")
    if fid in ("0", 0):
        return None
    for s in snapshot.get("streams", []):
        if s.get("id") == fid:
            return s.get("kind")
    return "?"


SCORE_KEYS = (("MOTA", ("clear_mot", "mota")), ("MOTP (deg)", ("clear_mot", "motp_deg")),
              ("ID switches", ("clear_mot", "id_switches")), ("IDF1", ("identity", "idf1")),
              ("matches", ("clear_mot", "matches")),
              ("azimuth |err| mean (deg)", ("azimuth_error_deg", "mean_abs")))


def score_figures(path):
    with open(path, encoding="utf-8") as f:
        s = json.load(f)
    out = {}
    for name, (a, b) in SCORE_KEYS:
        out[name] = s.get(a, {}).get(b)
    return out


def fmt(v, digits=2):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--recorded", required=True)
    p.add_argument("--recorded-start-ns", type=int, required=True)
    p.add_argument("--replayed", required=True)
    p.add_argument("--replayed-start-ns", type=int, required=True)
    p.add_argument("--duration-s", type=float, default=1e9)
    p.add_argument("--recorded-score", default="")
    p.add_argument("--replayed-score", default="")
    p.add_argument("--match-ms", type=float, default=1.0,
                   help="capture times of one sample or frame in both runs (rounding only)")
    p.add_argument("--stream-gate-deg", type=float, default=10.0)
    p.add_argument("--json", default="")
    a = p.parse_args()

    rec, rep = read_log(a.recorded), read_log(a.replayed)
    result = {
        "sensors": compare_sensors(rec, rep, a.recorded_start_ns, a.replayed_start_ns,
                                   int(a.match_ms * 1e6)),
        "motor": compare_motor(rec, rep, a.recorded_start_ns, a.replayed_start_ns,
                               int(a.duration_s * 1e9)),
        "association": compare_association(rec, rep, a.recorded_start_ns, a.replayed_start_ns,
                                           a.stream_gate_deg),
    }
    if a.recorded_score and a.replayed_score:
        result["scores"] = {"recorded": score_figures(a.recorded_score),
                            "replayed": score_figures(a.replayed_score)}

    print("## Replay against the recording\n")
    print("| sensor | recorded | replayed | matched | same count | azimuth Δ median / max (°) |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, r in result["sensors"].items():
        d = r["azimuth_diff_deg"]
        print(f"| {name} | {r['recorded']} | {r['replayed']} | {r['matched_fraction']:.1%} | "
              f"{r['same_count_fraction']:.1%} | {fmt(d.get('median_abs'), 3)} / "
              f"{fmt(d.get('max_abs'), 3)} |")
    m = result["motor"]
    if m.get("yaw_diff_deg", {}).get("n"):
        d = m["yaw_diff_deg"]
        print(f"\nMotor (replay backend): body yaw Δ mean {d['mean_abs']:.2f}°, max "
              f"{d['max_abs']:.2f}° over {d['n']} states; best-fitting shift "
              f"{m['best_shift_ms']} ms (recorded speed up to "
              f"{m['max_recorded_speed_deg_s']:.0f}°/s).")
    s = result["association"]
    d = s["azimuth_diff_deg"]
    print(f"\nAssociation: {s['snapshots_common']} snapshots at the same scene time; "
          f"{s['matched_fraction']:.1%} of {s['active_streams']} active recorded streams have a "
          f"replayed one of their kind within {a.stream_gate_deg:g}° (Δ median "
          f"{fmt(d.get('median_abs'))}°); same focus kind in {s['same_focus_kind_fraction']:.1%}; "
          f"events too late for association's delay: {s['late_recorded']['late_fraction']:.1%} "
          f"recorded, {s['late_replayed']['late_fraction']:.1%} replayed.")
    if "scores" in result:
        print("\n| score | recorded | replayed |\n|---|---:|---:|")
        for name, _ in SCORE_KEYS:
            print(f"| {name} | {fmt(result['scores']['recorded'][name], 3)} | "
                  f"{fmt(result['scores']['replayed'][name], 3)} |")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(result, f, indent=2, sort_keys=True)
            f.write("\n")


if __name__ == "__main__":
    sys.exit(main())

#pragma once
// From what the system wrote (stream snapshots, sensor events in an event log) and the scene's
// truth to the scorer's frames.
//
// Time: an event's time is its header's capture time (offline, the time base starts at 0 at the
// recording's first sample, like the truth's t_s). Each truth frame at t is scored against the
// latest observation at or before t, if it is no older than the staleness bound; older or none
// means "no hypotheses" at t.
//
// Default staleness bounds (max_staleness_s <= 0 picks them), from the cycles in DESIGN.md:
//   streams 0.3 s  (snapshots every 100 ms, plus slack for one lost or late snapshot and more)
//   sound   0.1 s  (sound frames every 30-40 ms; a group heard is not a person remembered)
//   face    0.4 s  (face frames every 150-200 ms, two cycles)
//   stereo  0.2 s  (stereo frames every 50 ms, with slack)

#include <optional>
#include <string>
#include <vector>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sim/score.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::sim {

enum class HypothesisKind { kStreams, kSound, kFace, kStereo };
const char* to_string(HypothesisKind kind);  // "streams", "sound", "face", "stereo"
// Throws std::invalid_argument listing the accepted names.
HypothesisKind parse_hypothesis_kind(const std::string& name);
double default_max_staleness_s(HypothesisKind kind);

// Whether a person counts for a kind of hypotheses: streams — speaking or face visible; sound —
// speaking; face — face visible; stereo — in view and not occluded (stereo sees bodies, not faces).
bool counts_for(const PersonTruth& person, HypothesisKind kind);

// One observation: the hypotheses the system stated at time t_s (world azimuths).
struct TimedHypotheses {
  double t_s = 0.0;
  std::vector<Hypothesis> hypotheses;
};

// One per person: every association stream, and every single stream that is a member of no
// association stream (in this snapshot) and joins no live stream (joining_id); ended streams are
// skipped. Azimuths are world already.
std::vector<Hypothesis> hypotheses_from_snapshot(const v1::StreamSnapshot& snapshot);

// The body yaw at t_s from the truth (nearest frame; the first/last outside their span).
double truth_body_yaw_at(const std::vector<TruthFrame>& truth, double t_s);

// Observations of one kind from a log, in time order. Sensor detections are in the body frame and
// become world azimuths with the truth's body yaw at their capture time. Sensor detections have no
// track identity: sound — one hypothesis per event (its best candidate), id = group_id + 1, events
// of the same capture time form one observation; face — id = 1 + index in the frame; stereo — the
// same. ID metrics on sensor kinds therefore say little; MOTP, misses and coverage are the point.
// Stops at damage in the log and reports it through `damage` (if given).
std::vector<TimedHypotheses> read_observations(eventlog::EventLogReader& reader,
                                               HypothesisKind kind,
                                               const std::vector<TruthFrame>& truth,
                                               std::optional<eventlog::LogError>* damage = nullptr);

// One score frame per truth frame, with the latest observation within max_staleness_s (<= 0:
// default_max_staleness_s(kind)); observations must be in time order.
std::vector<ScoreFrame> resample(const std::vector<TruthFrame>& truth,
                                 const std::vector<TimedHypotheses>& observations,
                                 HypothesisKind kind, double max_staleness_s = 0.0);

}  // namespace sigtrack::sim

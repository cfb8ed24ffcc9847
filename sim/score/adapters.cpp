#include <algorithm>
#include <set>
#include <stdexcept>

#include "sigtrack/sim/score_adapters.hpp"

namespace sigtrack::sim {

const char* to_string(HypothesisKind kind) {
  switch (kind) {
    case HypothesisKind::kStreams:
      return "streams";
    case HypothesisKind::kSound:
      return "sound";
    case HypothesisKind::kFace:
      return "face";
    case HypothesisKind::kStereo:
      return "stereo";
  }
  return "?";
}

HypothesisKind parse_hypothesis_kind(const std::string& name) {
  for (auto k : {HypothesisKind::kStreams, HypothesisKind::kSound, HypothesisKind::kFace,
                 HypothesisKind::kStereo})
    if (name == to_string(k)) return k;
  throw std::invalid_argument("unknown hypothesis kind '" + name +
                              "' (expected: streams, sound, face, stereo)");
}

double default_max_staleness_s(HypothesisKind kind) {
  switch (kind) {
    case HypothesisKind::kStreams:
      return 0.3;
    case HypothesisKind::kSound:
      return 0.1;
    case HypothesisKind::kFace:
      return 0.4;
    case HypothesisKind::kStereo:
      return 0.2;
  }
  return 0.3;
}

bool counts_for(const PersonTruth& p, HypothesisKind kind) {
  switch (kind) {
    case HypothesisKind::kStreams:
      return p.speaking || p.face_visible;
    case HypothesisKind::kSound:
      return p.speaking;
    case HypothesisKind::kFace:
      return p.face_visible;
    case HypothesisKind::kStereo:
      return p.in_view && !p.occluded;
  }
  return false;
}

std::vector<Hypothesis> hypotheses_from_snapshot(const v1::StreamSnapshot& snapshot) {
  std::set<std::uint64_t> members;
  for (const auto& s : snapshot.streams())
    if (s.kind() == v1::STREAM_ASSOCIATION && s.state() != v1::STREAM_ENDED)
      members.insert(s.member_ids().begin(), s.member_ids().end());
  std::set<std::uint64_t> live;
  for (const auto& s : snapshot.streams())
    if (s.state() != v1::STREAM_ENDED) live.insert(s.id());
  std::vector<Hypothesis> out;
  for (const auto& s : snapshot.streams()) {
    if (s.state() == v1::STREAM_ENDED) continue;
    if (s.kind() != v1::STREAM_ASSOCIATION && members.contains(s.id())) continue;
    // A stream joining another (sig-association's joining_id) is that person, not another one.
    if (s.joining_id() != 0 && live.contains(s.joining_id())) continue;
    // A speaker stream on its own says who talks, not where (paper 2 §3.3: one speaker at a
    // time, no direction): it is no located hypothesis, so it is neither a match nor a false
    // positive. Inside an association stream it counts through the association's position.
    if (s.kind() == v1::STREAM_SPEAKER) continue;
    out.push_back(Hypothesis{s.id(), s.azimuth_deg()});
  }
  return out;
}

double truth_body_yaw_at(const std::vector<TruthFrame>& truth, double t_s) {
  if (truth.empty()) return 0.0;
  const auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                                   [](const TruthFrame& f, double t) { return f.t_s < t; });
  if (it == truth.begin()) return it->body_yaw_deg;
  if (it == truth.end()) return truth.back().body_yaw_deg;
  const auto before = std::prev(it);
  return (t_s - before->t_s) <= (it->t_s - t_s) ? before->body_yaw_deg : it->body_yaw_deg;
}

std::vector<TimedHypotheses> read_observations(eventlog::EventLogReader& reader,
                                               HypothesisKind kind,
                                               const std::vector<TruthFrame>& truth,
                                               std::optional<eventlog::LogError>* damage) {
  const v1::MessageType wanted = [&] {
    switch (kind) {
      case HypothesisKind::kStreams:
        return v1::STREAM_SNAPSHOT;
      case HypothesisKind::kSound:
        return v1::SOUND_EVENT;
      case HypothesisKind::kFace:
        return v1::FACE_FRAME;
      case HypothesisKind::kStereo:
        return v1::STEREO_FRAME;
    }
    return v1::STREAM_SNAPSHOT;
  }();
  std::vector<TimedHypotheses> out;
  while (auto rec = reader.next()) {
    if (rec->type != wanted) continue;
    TimedHypotheses obs;
    auto body_to_world = [&](double body_deg) {
      return azimuth_difference_deg(body_deg + truth_body_yaw_at(truth, obs.t_s), 0.0);
    };
    switch (kind) {
      case HypothesisKind::kStreams: {
        v1::StreamSnapshot m;
        if (!m.ParseFromString(rec->payload)) continue;
        obs.t_s = static_cast<double>(m.header().capture_time_ns()) * 1e-9;
        obs.hypotheses = hypotheses_from_snapshot(m);
        break;
      }
      case HypothesisKind::kSound: {
        v1::SoundEvent m;
        if (!m.ParseFromString(rec->payload) || m.candidates().empty()) continue;
        obs.t_s = static_cast<double>(m.header().capture_time_ns()) * 1e-9;
        obs.hypotheses.push_back(
            Hypothesis{m.group_id() + 1ULL, body_to_world(m.candidates(0).azimuth_deg())});
        break;
      }
      case HypothesisKind::kFace: {
        v1::FaceFrame m;
        if (!m.ParseFromString(rec->payload)) continue;
        obs.t_s = static_cast<double>(m.header().capture_time_ns()) * 1e-9;
        for (int i = 0; i < m.faces_size(); ++i)
          obs.hypotheses.push_back(Hypothesis{static_cast<std::uint64_t>(i) + 1,
                                              body_to_world(m.faces(i).azimuth_deg())});
        break;
      }
      case HypothesisKind::kStereo: {
        v1::StereoFrame m;
        if (!m.ParseFromString(rec->payload)) continue;
        obs.t_s = static_cast<double>(m.header().capture_time_ns()) * 1e-9;
        for (int i = 0; i < m.objects_size(); ++i)
          obs.hypotheses.push_back(Hypothesis{static_cast<std::uint64_t>(i) + 1,
                                              body_to_world(m.objects(i).azimuth_deg())});
        break;
      }
    }
    // Sound groups of one frame share a capture time: one observation.
    if (kind == HypothesisKind::kSound && !out.empty() && out.back().t_s == obs.t_s)
      out.back().hypotheses.insert(out.back().hypotheses.end(), obs.hypotheses.begin(),
                                   obs.hypotheses.end());
    else
      out.push_back(std::move(obs));
  }
  if (damage != nullptr) *damage = reader.error();
  // Logs are in arrival order; capture times of one node are monotonic, but keep it robust.
  std::stable_sort(out.begin(), out.end(), [](const TimedHypotheses& a, const TimedHypotheses& b) {
    return a.t_s < b.t_s;
  });
  return out;
}

std::vector<ScoreFrame> resample(const std::vector<TruthFrame>& truth,
                                 const std::vector<TimedHypotheses>& observations,
                                 HypothesisKind kind, double max_staleness_s) {
  if (max_staleness_s <= 0) max_staleness_s = default_max_staleness_s(kind);
  // Truth times are multiples of 10 ms written as decimals: allow for their rounding.
  constexpr double kTimeSlack_s = 1e-6;
  std::vector<ScoreFrame> out;
  out.reserve(truth.size());
  std::size_t next = 0;  // first observation after the current truth time
  for (const auto& tf : truth) {
    ScoreFrame f;
    f.t_s = tf.t_s;
    for (const auto& p : tf.people)
      f.truth.push_back(GroundTruthObject{p.name, p.world_azimuth_deg, counts_for(p, kind)});
    while (next < observations.size() && observations[next].t_s <= tf.t_s + kTimeSlack_s) ++next;
    if (next > 0) {
      const auto& obs = observations[next - 1];
      if (tf.t_s - obs.t_s <= max_staleness_s + kTimeSlack_s) f.hypotheses = obs.hypotheses;
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace sigtrack::sim

#include "sigtrack/association/stream_formation.hpp"

#include <algorithm>
#include <cmath>

namespace sigtrack::association {
namespace {
// Larger than any mismatch of a confirmed stream (face: rank + distance share < max rank + 1).
constexpr double kTentativePenalty = 1000.0;
}  // namespace

double harmonic_mismatch(double a, double b, int max_n, double tolerance) {
  if (!(a > 0.0) || !(b > 0.0)) return -1.0;
  const double r = std::max(a, b) / std::min(a, b);
  const double n = std::round(r);
  if (n < 1.0 || n > static_cast<double>(max_n)) return -1.0;
  const double err = std::abs(r / n - 1.0);
  // A relation n:1 ranks behind every 1:1 one (the same voice before an octave error).
  return err <= tolerance ? err + (n - 1.0) * tolerance : -1.0;
}

StreamFormation::StreamFormation(const FormationSettings& formation,
                                 const DeassociationRules& deassociation)
    : formation_(formation), deassociation_(deassociation) {}

Stream* StreamFormation::find(std::uint64_t key) {
  for (auto& s : streams_)
    if (s->key() == key) return s.get();
  return nullptr;
}

const Stream* StreamFormation::find(std::uint64_t key) const {
  for (const auto& s : streams_)
    if (s->key() == key) return s.get();
  return nullptr;
}

bool StreamFormation::accepts(const Stream& s, Nanos t_ns) const {
  if (s.ended()) return false;
  const Nanos gap = t_ns - s.last_event_ns();
  const double limit_ms =
      s.association() != 0 ? deassociation_.missing_ms : formation_.stream_keepalive_ms;
  return static_cast<double>(gap) <= limit_ms * 1e6;
}

double StreamFormation::mismatch(const Stream& s, const Observation& o) const {
  if (s.modality() != o.modality || !accepts(s, o.time_ns)) return -1.0;
  switch (o.modality) {
    case Modality::kSound: {
      const double h = harmonic_mismatch(s.f0_hz(), o.f0_hz, formation_.max_harmonic_number,
                                         formation_.harmonic_tolerance);
      if (h < 0.0) return -1.0;
      const double daz = s.sound_azimuth_mismatch_deg(o);
      if (!(daz <= formation_.sound_max_azimuth_diff_deg)) return -1.0;
      return daz / formation_.sound_max_azimuth_diff_deg + h / formation_.harmonic_tolerance;
    }
    case Modality::kFace: {
      int rank = -1;
      const int max_rank = std::max(1, formation_.face_id_max_rank);
      for (int i = 0; i < static_cast<int>(o.labels.size()) && i < max_rank; ++i)
        if (o.labels[static_cast<std::size_t>(i)].name == s.label()) {
          rank = i;
          break;
        }
      // An unrecognised face may be anybody's: behind the streams whose ID it has.
      if (rank < 0 && formation_.face_unknown_matches_any &&
          ((!o.labels.empty() && o.labels.front().name == kUnknownLabel) ||
           s.label() == kUnknownLabel))
        rank = max_rank;
      if (rank < 0) return -1.0;
      const Position p = s.position_at(o.time_ns);
      const Position q{o.azimuth_deg, o.distance_m, o.elevation_deg};
      if (!within_face_gate(p, q, formation_.face_max_distance_m,
                            formation_.face_range_tolerance_rel))
        return -1.0;
      // Ranked by ID, then by the distance across the line of sight (the accurate one).
      const double across = 0.5 * (p.distance_m + q.distance_m) *
                            azimuth_distance_deg(p.azimuth_deg, q.azimuth_deg) *
                            (3.14159265358979323846 / 180.0);
      return rank + 0.999 * std::min(1.0, across / formation_.face_max_distance_m);
    }
    case Modality::kStereo: {
      const Position p = s.position_at(o.time_ns);
      const double d = floor_distance_m(p, Position{o.azimuth_deg, o.distance_m, o.elevation_deg});
      if (!(d <= formation_.stereo_max_distance_m)) return -1.0;
      return d / formation_.stereo_max_distance_m;
    }
    case Modality::kSpeaker: {
      // "Always connected to a speaker stream" (paper 2 §3.5) — of the same speaker: the stream's
      // name among the event's best face_id_max_rank (ours: otherwise a change of speaker would
      // relabel the previous speaker's stream and its association stream). A dormant stream (an
      // association member) takes its speaker back the same way, or (speaker_wakes_on_best_name)
      // only from an event that names it best.
      int rank = -1;
      const int max_rank = std::max(1, formation_.face_id_max_rank);
      for (int i = 0; i < static_cast<int>(o.labels.size()) && i < max_rank; ++i)
        if (o.labels[static_cast<std::size_t>(i)].name == s.label()) {
          rank = i;
          break;
        }
      const Nanos gap = o.time_ns - s.last_event_ns();
      const bool live = static_cast<double>(gap) <= formation_.stream_keepalive_ms * 1e6;
      // A young live stream takes any speaker: its first name may be the wrong one (re-voted).
      if (rank < 0 && live &&
          s.events() < static_cast<std::uint64_t>(formation_.speaker_established_events))
        rank = max_rank;
      // A live stream not sure of its speaker yet takes an event naming its runner-up, behind a
      // stream whose own name the event gives at the same rank.
      if (rank < 0 && live && formation_.speaker_clear_vote_ratio > 0.0) {
        const auto votes = s.labels();
        if (votes.size() > 1 &&
            votes[0].probability < formation_.speaker_clear_vote_ratio * votes[1].probability)
          for (int i = 0; i < static_cast<int>(o.labels.size()) && i < max_rank; ++i)
            if (o.labels[static_cast<std::size_t>(i)].name == votes[1].name) {
              rank = std::min(i + 1, max_rank);
              break;
            }
      }
      if (rank < 0) return -1.0;
      if (!live && rank > 0 && formation_.speaker_wakes_on_best_name) return -1.0;
      return rank + std::min(0.999, static_cast<double>(gap) * 1e-10);
    }
  }
  return -1.0;
}

void StreamFormation::connect(const std::vector<Observation>& observations) {
  std::size_t i = 0;
  while (i < observations.size()) {
    std::size_t j = i + 1;
    while (j < observations.size() && observations[j].time_ns == observations[i].time_ns &&
           observations[j].modality == observations[i].modality)
      ++j;
    connect_frame(&observations[i], j - i);
    i = j;
  }
}

void StreamFormation::connect_frame(const Observation* obs, std::size_t n) {
  pairs_.clear();
  for (std::size_t k = 0; k < streams_.size(); ++k) {
    const Stream& s = *streams_[k];
    if (s.ended() || s.modality() != obs[0].modality) continue;
    for (std::size_t i = 0; i < n; ++i) {
      // Heard while the motor ran: only a confirmed stream, a person's, may take it.
      if (obs[i].joins_only && !s.confirmed()) continue;
      double c = mismatch(s, obs[i]);
      // "If there are multiple candidates, the most reliable one is selected" (paper 1 §4.3): a
      // stream's reliability grows with its age up to reliability_age_ms; without this, two
      // streams 10° apart split one talker's ±5° events between them for good (ours).
      if (c >= 0.0 && formation_.reliability_age_ms > 0.0) {
        const double age_ms = ns_to_ms(obs[i].time_ns - s.start_ns());
        c += 2.0 * (1.0 - std::clamp(age_ms / formation_.reliability_age_ms, 0.0, 1.0));
      }
      // A confirmed stream beats a tentative one: an outlier that started a stream must not
      // split the person's events between two streams (ours).
      if (c >= 0.0 && !s.confirmed()) c += kTentativePenalty;
      if (c >= 0.0)
        pairs_.push_back(Pair{c, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k)});
    }
  }
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.stream < b.stream;
  });
  obs_taken_.assign(n, 0);
  stream_taken_.assign(streams_.size(), 0);
  for (const Pair& p : pairs_) {
    if (obs_taken_[p.obs] || stream_taken_[p.stream] || streams_[p.stream]->ended()) continue;
    obs_taken_[p.obs] = 1;
    stream_taken_[p.stream] = 1;
    Stream& s = *streams_[p.stream];
    const bool was_confirmed = s.confirmed();
    s.add(obs[p.obs]);
    ++stats_.connected;
    if (!was_confirmed && s.confirmed()) absorb_tentative_beside(s, obs[p.obs].time_ns);
  }
  for (std::size_t i = 0; i < n; ++i) {
    ++stats_.observations;
    if (obs_taken_[i]) continue;
    // By place: another harmonic group of this frame within the gate of a stream that took one of
    // the frame's groups is the same voice, split by the grouping.
    if (obs[i].modality == Modality::kSound && formation_.sound_streams_by_place) {
      bool beside = false;
      for (std::size_t k = 0; k < stream_taken_.size() && !beside; ++k)
        beside = stream_taken_[k] && streams_[k]->sound_azimuth_mismatch_deg(obs[i]) <=
                                         formation_.sound_max_azimuth_diff_deg;
      if (beside) {
        ++stats_.absorbed;
        continue;
      }
    }
    if (obs[i].joins_only) {
      ++stats_.not_joined;
      continue;
    }
    streams_.push_back(std::make_unique<Stream>(next_key(), next_id(), obs[i], formation_));
    ++stats_.streams_started;
    if (obs[i].modality == Modality::kSound && remembered_behind(obs[i])) {
      streams_.back()->start_behind();
      ++stats_.started_behind;
    }
  }
}

void StreamFormation::absorb_tentative_beside(Stream& s, Nanos t_ns) {
  // A voice's first events, ±5° about it, may start two tentative streams about one gate apart
  // that split the events between them; the first confirmed then stands for the talker from the
  // events of half the spread, its mean off by half a gate (the four-in-turn replay: 12°), while
  // the other confirms later beside it as a second person. The tentative streams of the same voice
  // (F0 1:1) within the duplicate gate of a stream being confirmed are its events too (ours).
  if (!formation_.absorb_tentative_duplicates || !formation_.merge_duplicates ||
      s.modality() != Modality::kSound || s.f0_hz() <= 0.0)
    return;
  const double gate = formation_.duplicate_gate_factor * formation_.sound_max_azimuth_diff_deg;
  const Position here = s.position_at(t_ns);
  for (auto& op : streams_) {
    Stream& o = *op;
    if (&o == &s || o.ended() || o.confirmed() || o.modality() != Modality::kSound ||
        !accepts(o, t_ns))
      continue;
    if (harmonic_mismatch(s.f0_hz(), o.f0_hz(), 1, formation_.harmonic_tolerance) < 0.0) continue;
    if (!(azimuth_distance_deg(here.azimuth_deg, o.position_at(t_ns).azimuth_deg) <= gate))
      continue;
    s.absorb(o);
    o.end();
    ++stats_.tentative_absorbed;
  }
}

bool StreamFormation::remembered_behind(const Observation& o) const {
  if (!formation_.resolve_front_back || formation_.front_back_memory_ms <= 0.0 || !o.located() ||
      o.f0_hz <= 0.0)
    return false;
  const double front = o.azimuth_deg;
  const double back =
      wrap_azimuth_deg(candidate_world_deg(o.body_azimuth_deg, o.body_yaw_deg, true));
  const double gate = formation_.sound_max_azimuth_diff_deg;
  // Near the side line the two readings are within the gate of each other: nothing to choose.
  if (azimuth_distance_deg(front, back) <= 2.0 * gate) return false;
  bool behind = false;
  for (const auto& e : ended_behind_) {
    if (ns_to_ms(o.time_ns - e.ended_ns) > formation_.front_back_memory_ms) continue;
    if (harmonic_mismatch(e.f0_hz, o.f0_hz, 1, formation_.harmonic_tolerance) < 0.0) continue;
    if (azimuth_distance_deg(front, e.azimuth_deg) <= gate) return false;  // in front as well
    behind = behind || azimuth_distance_deg(back, e.azimuth_deg) <= gate;
  }
  return behind;
}

void StreamFormation::expire(Nanos now_ns, std::vector<std::uint64_t>& ended) {
  std::erase_if(ended_behind_, [&](const EndedBehind& e) {
    return ns_to_ms(now_ns - e.ended_ns) > formation_.front_back_memory_ms;
  });
  for (auto& s : streams_) {
    if (s->ended() || accepts(*s, now_ns)) continue;
    s->end();
    ended.push_back(s->key());
    ++stats_.streams_ended;
    if (s->modality() == Modality::kSound && s->side_resolved() && s->behind() &&
        s->f0_hz() > 0.0 && formation_.front_back_memory_ms > 0.0)
      ended_behind_.push_back({now_ns, s->position_at(s->last_event_ns()).azimuth_deg, s->f0_hz()});
  }
}

void StreamFormation::purge_ended() {
  std::erase_if(streams_, [](const std::unique_ptr<Stream>& s) { return s->ended(); });
}

}  // namespace sigtrack::association

#include "sigtrack/association/snapshot.hpp"

#include <algorithm>
#include <cmath>

namespace sigtrack::association {

v1::StreamKind stream_kind(Modality m) {
  switch (m) {
    case Modality::kSound:
      return v1::STREAM_SOUND;
    case Modality::kFace:
      return v1::STREAM_FACE;
    case Modality::kSpeaker:
      return v1::STREAM_SPEAKER;
    case Modality::kStereo:
      return v1::STREAM_STEREO;
  }
  return v1::STREAM_KIND_UNSPECIFIED;
}

v1::StreamState stream_state(const Stream& s, Nanos t_ns, const FormationSettings& settings) {
  if (s.ended()) return v1::STREAM_ENDED;
  if (!s.confirmed()) return v1::STREAM_TENTATIVE;
  const double gap_ms = ns_to_ms(t_ns - s.last_event_ns());
  if (gap_ms <= settings.active_max_gap_ms) return v1::STREAM_ACTIVE;
  if (gap_ms <= settings.stream_keepalive_ms) return v1::STREAM_KEEP_ALIVE;
  return v1::STREAM_DORMANT;  // only members live this long (formation ends the others)
}

namespace {

void set_position(v1::Stream& m, const Position& p) {
  m.set_azimuth_deg(p.located() ? p.azimuth_deg : 0.0);
  m.set_has_distance(p.has_distance());
  m.set_distance_m(p.has_distance() ? p.distance_m : 0.0);
  m.set_has_elevation(!std::isnan(p.elevation_deg));
  m.set_elevation_deg(std::isnan(p.elevation_deg) ? 0.0 : p.elevation_deg);
}

void set_labels(v1::Stream& m, const std::vector<Label>& labels) {
  for (const auto& l : labels) {
    auto* id = m.add_labels();
    id->set_name(l.name);
    id->set_probability(l.probability);
  }
}

}  // namespace

void fill_snapshot(const StreamFormation& formation, const Associator& associator, Nanos t_ns,
                   const AssociationSettings& settings, v1::StreamSnapshot& out) {
  const auto& fs = settings.formation;
  // Unresolved means "a turn while it is heard would tell": not so when the sound heard while
  // turning is dropped (sound_motor_noise: drop), so nobody is asked to turn for nothing.
  const bool turn_tells =
      settings.intake.sound_motor_noise != IntakeSettings::MotorNoiseSound::kDrop;
  for (const auto& sp : formation.streams()) {
    const Stream& s = *sp;
    if (!s.confirmed() && !settings.publish_tentative_streams) continue;
    auto* m = out.add_streams();
    m->set_id(s.id());
    m->set_kind(stream_kind(s.modality()));
    set_position(*m, s.position_at(t_ns));
    set_labels(*m, s.labels());
    m->set_state(stream_state(s, t_ns, fs));
    m->set_start_time_ns(s.start_ns());
    m->set_last_event_time_ns(s.last_event_ns());
    m->set_f0_hz(s.f0_hz());
    m->set_age_ms(ns_to_ms(t_ns - s.start_ns()));
    m->set_association_id(associator.association_id_of(s));
    m->set_joining_id(associator.joining_id_of(s));
    m->set_event_count(s.events());
    m->set_yaw_extrapolated(s.yaw_flagged());
    m->set_front_back_unresolved(turn_tells && !s.side_resolved());
  }
  for (const auto& a : associator.associations()) {
    // A dissolved association whose id went on with its last member is not "ended" to a
    // subscriber: the track continues under the same id.
    if (a.ended && a.id_handed_over) continue;
    auto* m = out.add_streams();
    m->set_id(a.id);
    m->set_kind(v1::STREAM_ASSOCIATION);
    set_position(*m, a.position);
    m->set_start_time_ns(a.start_ns);
    m->set_age_ms(ns_to_ms(t_ns - a.start_ns));
    Nanos last = a.start_ns;
    std::uint64_t events = 0;
    double f0 = 0.0;
    bool flagged = false;
    bool unresolved = false;  // a sound member's side is not known yet
    v1::StreamState state = v1::STREAM_DORMANT;
    // Names from the members that have them (face, speaker), shares averaged.
    std::vector<Label> names;
    int named = 0;
    for (const auto k : a.members) {
      const Stream* s = formation.find(k);
      if (s == nullptr) continue;
      m->add_member_ids(s->id());
      last = std::max(last, s->last_event_ns());
      events += s->events();
      if (s->modality() == Modality::kSound) f0 = s->f0_hz();
      flagged = flagged || s->yaw_flagged();
      unresolved = unresolved || !s->side_resolved();
      const auto st = stream_state(*s, t_ns, fs);
      if (st == v1::STREAM_ACTIVE) state = v1::STREAM_ACTIVE;
      if (st == v1::STREAM_KEEP_ALIVE && state != v1::STREAM_ACTIVE) state = v1::STREAM_KEEP_ALIVE;
      const auto ls = s->labels();
      if (ls.empty()) continue;
      ++named;
      for (const auto& l : ls) {
        auto it = std::find_if(names.begin(), names.end(),
                               [&](const Label& x) { return x.name == l.name; });
        if (it == names.end())
          names.push_back(l);
        else
          it->probability += l.probability;
      }
    }
    for (auto& l : names) l.probability /= std::max(1, named);
    std::stable_sort(names.begin(), names.end(),
                     [](const Label& x, const Label& y) { return x.probability > y.probability; });
    set_labels(*m, names);
    m->set_state(a.ended ? v1::STREAM_ENDED : state);
    m->set_last_event_time_ns(last);
    m->set_f0_hz(f0);
    m->set_event_count(events);
    m->set_yaw_extrapolated(flagged);
    m->set_front_back_unresolved(turn_tells && unresolved);
  }
}

}  // namespace sigtrack::association

#include "sigtrack/association/association_engine.hpp"

#include <algorithm>
#include <cmath>

#include "sigtrack/association/snapshot.hpp"

namespace sigtrack::association {

AssociationEngine::AssociationEngine(AssociationSettings settings)
    : settings_(settings),
      intake_(settings_.intake),
      formation_(settings_.formation, settings_.deassociation),
      associator_(settings_, formation_),
      interval_ns_(std::max<Nanos>(1, ms_to_ns(settings_.association.sync_interval_ms))) {}

bool AssociationEngine::add(v1::MessageType type, const google::protobuf::Message& m) {
  switch (type) {
    case v1::SOUND_EVENT:
      return add(static_cast<const v1::SoundEvent&>(m));
    case v1::FACE_FRAME:
      return add(static_cast<const v1::FaceFrame&>(m));
    case v1::SPEAKER_EVENT:
      return add(static_cast<const v1::SpeakerEvent&>(m));
    case v1::STEREO_FRAME:
      return add(static_cast<const v1::StereoFrame&>(m));
    case v1::MOTOR_STATE:
      return add(static_cast<const v1::MotorState&>(m));
    default:
      return false;
  }
}

void AssociationEngine::process_until(Nanos t_ns) {
  released_.clear();
  intake_.release_until(t_ns, released_);
  for (const auto& o : released_) latest_seen_ns_ = std::max(latest_seen_ns_, o.time_ns);
  formation_.connect(released_);
}

void AssociationEngine::tick(Nanos t_ns, std::vector<v1::StreamSnapshot>& out) {
  process_until(t_ns);
  ended_.clear();
  formation_.expire(t_ns, ended_);
  associator_.tick(t_ns, ended_);
  v1::StreamSnapshot snap;
  snap.mutable_header()->set_capture_time_ns(t_ns);
  fill_snapshot(formation_, associator_, t_ns, settings_, snap);
  const BodyYaw yaw = intake_.body_yaw().at(t_ns);
  snap.set_body_yaw_deg(yaw.yaw_deg);
  const auto& st = intake_.stats();
  snap.set_events_processed(st.released);
  snap.set_too_late_events(st.too_late);
  snap.set_yaw_flagged_events(st.yaw_flagged);
  std::uint32_t tentative = 0;
  for (const auto& s : formation_.streams())
    if (!s->confirmed() && !s->ended()) ++tentative;
  snap.set_tentative_streams(tentative);
  out.push_back(std::move(snap));
  ++snapshots_;
  formation_.purge_ended();
  associator_.purge_ended();
}

void AssociationEngine::advance(Nanos now_ns, std::vector<v1::StreamSnapshot>& out) {
  const Nanos until = now_ns - intake_.delay_ns();
  if (!next_tick_) {
    // The first tick on the sync grid at or after the first processed time.
    const Nanos first = std::min(until, intake_.earliest_pending());
    Nanos k = first / interval_ns_;
    if (k * interval_ns_ < first) ++k;
    next_tick_ = k * interval_ns_;
  }
  while (*next_tick_ <= until) {
    tick(*next_tick_, out);
    *next_tick_ += interval_ns_;
  }
  process_until(until);
}

void AssociationEngine::finish(std::vector<v1::StreamSnapshot>& out) {
  Nanos last = latest_seen_ns_;
  // Everything still held, whatever its time.
  while (intake_.pending() > 0) {
    const Nanos t = intake_.earliest_pending();
    last = std::max(last, t);
    advance(std::max(t, last) + intake_.delay_ns(), out);
  }
  advance(last + intake_.delay_ns() + interval_ns_, out);
}

EngineStats AssociationEngine::stats() const {
  EngineStats s;
  s.intake = intake_.stats();
  s.formation = formation_.stats();
  s.association = associator_.stats();
  s.snapshots = snapshots_;
  return s;
}

}  // namespace sigtrack::association

#pragma once
// The Association module's algorithm on proto events, with injected time (paper 1 §4.3, paper 2
// §3.5): events go into the short-term memory as they arrive; advance(now) processes everything
// captured up to now - delay in capture-time order (world frame, stream formation) and runs a
// sync tick (association, de-association, a snapshot) at every multiple of sync_interval_ms that
// now - delay passed. No clock, thread or socket of its own: the node calls advance() from its
// loop, batch mode after each record with the record's arrival time.

#include <cstdint>
#include <optional>
#include <vector>

#include "sigtrack/association/associator.hpp"
#include "sigtrack/association/event_intake.hpp"
#include "sigtrack/association/stream_formation.hpp"
#include "sigtrack/association/types.hpp"
#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::association {

struct EngineStats {
  IntakeStats intake;
  FormationStats formation;
  AssociatorStats association;
  std::uint64_t snapshots = 0;
};

class AssociationEngine {
 public:
  explicit AssociationEngine(AssociationSettings settings = {});

  // Any event message (sound, face, speaker, stereo, motor); other types are ignored (false).
  bool add(v1::MessageType type, const google::protobuf::Message& event);
  bool add(const v1::SoundEvent& e) { return intake_.add(e); }
  bool add(const v1::FaceFrame& e) { return intake_.add(e); }
  bool add(const v1::SpeakerEvent& e) { return intake_.add(e); }
  bool add(const v1::StereoFrame& e) { return intake_.add(e); }
  bool add(const v1::MotorState& e) { return intake_.add(e); }
  bool add(Observation body_frame) { return intake_.add(std::move(body_frame)); }
  void add_motor_state(Nanos time_ns, double yaw_deg) { intake_.add_motor_state(time_ns, yaw_deg); }

  // Processes up to now_ns - delay; appends one snapshot per sync tick passed.
  void advance(Nanos now_ns, std::vector<v1::StreamSnapshot>& snapshots);
  // End of input: processes everything held (ticks up to the last event's time plus one tick).
  void finish(std::vector<v1::StreamSnapshot>& snapshots);

  // The next sync tick's time (empty before the first advance()).
  std::optional<Nanos> next_tick_ns() const { return next_tick_; }
  const StreamFormation& formation() const { return formation_; }
  const Associator& associator() const { return associator_; }
  const EventIntake& intake() const { return intake_; }
  EngineStats stats() const;
  const AssociationSettings& settings() const { return settings_; }

 private:
  void process_until(Nanos t_ns);
  void tick(Nanos t_ns, std::vector<v1::StreamSnapshot>& snapshots);

  AssociationSettings settings_;
  EventIntake intake_;
  StreamFormation formation_;
  Associator associator_;
  Nanos interval_ns_;
  std::optional<Nanos> next_tick_;
  Nanos latest_seen_ns_ = 0;
  std::vector<Observation> released_;  // scratch
  std::vector<std::uint64_t> ended_;   // scratch
  std::uint64_t snapshots_ = 0;
};

}  // namespace sigtrack::association

#pragma once
// The short-term memory of paper 1 §4.3 / paper 2 §3.5 with the processing delay: sensor events
// come in arrival order from nodes with different cycles and latencies (paper 2, Table 2); they are
// held until `delay_ms` after their capture time has passed and then handed on in capture-time
// order, each converted to the world frame with the body yaw at its capture time.
//
// An event whose capture time has already been handed on (it came later than the delay) cannot
// be put in order any more: it is dropped and counted (too_late). Motor states are kept for the
// short-term memory (2 s) to interpolate the body yaw.

#include <cstdint>
#include <queue>
#include <vector>

#include "sigtrack/association/body_yaw.hpp"
#include "sigtrack/association/types.hpp"
#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::association {

struct IntakeStats {
  std::uint64_t accepted = 0;      // observations queued
  std::uint64_t released = 0;      // observations handed on
  std::uint64_t too_late = 0;      // observations dropped: their time had been processed
  std::uint64_t motor_noise = 0;   // sound events dropped: heard while the motor ran
  std::uint64_t yaw_flagged = 0;   // released without a bracketing or near motor state
  std::uint64_t motor_states = 0;  // motor states taken
  std::uint64_t motor_too_late = 0;
};

class EventIntake {
 public:
  explicit EventIntake(IntakeSettings settings = {});

  // Each sensor event becomes one observation per detection (a face frame's faces, a stereo
  // frame's objects); false if the event was dropped as too late (or had nothing in it).
  bool add(const v1::SoundEvent& event);
  bool add(const v1::FaceFrame& frame);
  bool add(const v1::SpeakerEvent& event);
  bool add(const v1::StereoFrame& frame);
  bool add(const v1::MotorState& state);
  // A body-frame observation as the event converters make it (tests build them by hand).
  bool add(Observation observation);
  void add_motor_state(Nanos time_ns, double body_yaw_deg);

  // Hands on, in capture-time order, every observation captured at or before `until_ns`,
  // converted to the world frame; later calls must not go back in time.
  void release_until(Nanos until_ns, std::vector<Observation>& out);

  // The processing delay: the engine releases up to now - delay.
  Nanos delay_ns() const { return delay_ns_; }
  // Everything at or before this time has been handed on (INT64_MIN before the first release).
  Nanos released_until() const { return released_until_; }
  // Capture time of the earliest observation still held (INT64_MAX if none).
  Nanos earliest_pending() const;
  std::size_t pending() const { return pending_.size(); }
  const BodyYawEstimator& body_yaw() const { return yaw_; }
  const IntakeStats& stats() const { return stats_; }
  const IntakeSettings& settings() const { return settings_; }

 private:
  struct Later {
    bool operator()(const Observation& a, const Observation& b) const {
      return a.time_ns != b.time_ns ? a.time_ns > b.time_ns : a.sequence > b.sequence;
    }
  };
  bool too_late(Nanos time_ns);

  IntakeSettings settings_;
  Nanos delay_ns_;
  Nanos memory_ns_;
  BodyYawEstimator yaw_;
  std::priority_queue<Observation, std::vector<Observation>, Later> pending_;
  Nanos released_until_;
  std::uint64_t sequence_ = 0;
  IntakeStats stats_;
};

// The direction of a sound event: the vertex of the parabola through the log beliefs of the best
// candidate and its grid neighbours (each within `window_deg`), which undoes the grid's rounding
// (candidates every 5°, paper 1 §4.1); the best candidate where there is no such peak, or for
// window_deg 0. NaN if it has no candidates.
double sound_event_azimuth_deg(const v1::SoundEvent& event, double window_deg);

}  // namespace sigtrack::association

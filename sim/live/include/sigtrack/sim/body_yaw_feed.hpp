#pragma once
// The body yaw that closes the loop in a live simulation: motor state events (capture time, yaw,
// velocity) in, the body's yaw and turning rate at any capture time out, for the simulator's
// sources to render with. One feed per node, shared by its sources; thread-safe (the transport's
// thread updates it while a source's reader thread asks it).

#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sim/scene_audio.hpp"  // BodyMotion

namespace sigtrack::v1 {
class MotorState;
}

namespace sigtrack::sim {

// One motor state: when it was measured (master time base), the body's yaw (room/world frame,
// counter-clockwise) and how fast it turned.
struct MotorSample {
  clock::Nanos capture_time_ns = 0;
  double yaw_deg = 0.0;
  double velocity_deg_s = 0.0;
};

struct BodyYawFeedOptions {
  // Past the newest motor state the yaw goes on at that state's velocity for at most this long,
  // then holds and the rate is taken as 0. A source renders the present while the newest state is
  // a motor cycle (100 ms in both papers) plus the network's delay old; 250 ms covers one missed
  // state, and a motor silent for longer is taken as stopped rather than turning forever.
  double max_extrapolation_s = 0.25;
  // Motor states kept, oldest dropped: a minute at the 100 ms motor cycle (a source asks for the
  // present, a late source at most a block or a frame back).
  std::size_t max_samples = 600;
};

class BodyYawFeed {
 public:
  explicit BodyYawFeed(BodyYawFeedOptions options = {});

  // Adds a motor state; states may arrive out of order (kept sorted by capture time), a second
  // state with the same capture time replaces the first.
  void update(const MotorSample& sample);
  bool has_motor_state() const;
  std::size_t size() const;

  // The body at a capture time: between two motor states, yaw (the shorter way round) and
  // velocity interpolated linearly; past the newest, extrapolated at its velocity within
  // max_extrapolation_s, then held (rate 0); before the oldest, the oldest yaw held (rate 0).
  // Nothing before any motor state has arrived: the caller then follows the scene's own body-yaw
  // key-frames (open loop), as the simulator's sources do.
  std::optional<BodyMotion> motion_at(clock::Nanos capture_time_ns) const;
  std::optional<double> yaw_at(clock::Nanos capture_time_ns) const;

  const BodyYawFeedOptions& options() const { return options_; }

 private:
  BodyYawFeedOptions options_;
  mutable std::mutex mutex_;
  std::deque<MotorSample> samples_;  // ascending capture time
};

// The feed update a MotorState message carries: header.capture_time_ns, body_yaw_deg,
// velocity_deg_s. Nothing for a motor in MOTOR_ERROR (its yaw sensor is lost: the reading is not
// where the body is).
std::optional<MotorSample> motor_sample(const v1::MotorState& state);
// Feeds `state` to `feed`; false if it carried no usable yaw.
bool update_from_motor_state(BodyYawFeed& feed, const v1::MotorState& state);

}  // namespace sigtrack::sim

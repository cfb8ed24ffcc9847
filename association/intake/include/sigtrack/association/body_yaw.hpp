#pragma once
// The body yaw at an event's capture time from the motor states in the short-term memory (paper 1
// §4.3: "a motor direction when an auditory or a visual event appeared is estimated from motor
// events"; paper 2 §3.5: "synchronization interpolates a motor event by linear regression").
//
// The estimate is the least-squares line through the `regression_states_each_side` motor states
// before and after the time, evaluated at the time. When no state follows the time, the line
// through the last states is extrapolated up to max_extrapolation_ms past the last state; beyond
// that (or before the first state) the nearest state's yaw is used and the estimate is flagged.

#include <deque>
#include <optional>

#include "sigtrack/association/types.hpp"

namespace sigtrack::association {

struct BodyYaw {
  double yaw_deg = 0.0;
  bool bracketed = false;  // motor states before and after the time
  bool flagged = false;    // not bracketed and beyond the extrapolation bound (or no state at all)
};

class BodyYawEstimator {
 public:
  explicit BodyYawEstimator(MotorSettings settings = {}) : settings_(settings) {}

  // A motor state (world-frame body yaw at its capture time). States may come out of order;
  // a state at a time already held replaces it.
  void add(Nanos time_ns, double yaw_deg);
  // Drops the states older than `time_ns`, keeping the newest of them (for later extrapolation).
  void forget_before(Nanos time_ns);

  BodyYaw at(Nanos time_ns) const;
  bool empty() const { return states_.empty(); }
  std::size_t size() const { return states_.size(); }

 private:
  struct State {
    Nanos time_ns;
    double yaw_deg;  // unwrapped against the previous state
  };
  MotorSettings settings_;
  std::deque<State> states_;  // by time
};

}  // namespace sigtrack::association

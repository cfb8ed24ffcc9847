#pragma once
// The body's velocity in the published motor state: the least-squares slope of the potentiometer
// readings over the last window. The controller's own derivative is filtered for the loop (fast
// enough for the D term) and at rest still carries the sensor's noise, about ±10 deg/s for 1 mV
// at 5 ms readings. Consumers need a quiet figure when the body stands still: sig-sound flags
// motor noise above 1 deg/s, and the simulator renders motor noise from this velocity. For
// readings of noise sigma over a window T with N readings the slope's sigma is
// sigma * sqrt(12 / (N T^2)): 0.09 deg, 40 readings over 200 ms give 0.25 deg/s.

#include <deque>
#include <utility>

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::motor {

class VelocityEstimator {
 public:
  explicit VelocityEstimator(double window_ms);

  void add(clock::Nanos time_ns, double yaw_deg);
  // deg/s; 0 until two readings span some time.
  double velocity_deg_s() const;
  void reset() { readings_.clear(); }

 private:
  clock::Nanos window_ns_;
  std::deque<std::pair<clock::Nanos, double>> readings_;
};

}  // namespace sigtrack::motor

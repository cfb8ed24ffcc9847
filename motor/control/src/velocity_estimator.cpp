#include "sigtrack/motor/velocity_estimator.hpp"

#include <cmath>

namespace sigtrack::motor {

VelocityEstimator::VelocityEstimator(double window_ms)
    : window_ns_(static_cast<clock::Nanos>(std::llround(window_ms * 1e6))) {}

void VelocityEstimator::add(clock::Nanos time_ns, double yaw_deg) {
  if (!readings_.empty() && time_ns < readings_.back().first) readings_.clear();  // clock reset
  readings_.emplace_back(time_ns, yaw_deg);
  while (readings_.size() > 2 && time_ns - readings_.front().first > window_ns_)
    readings_.pop_front();
}

double VelocityEstimator::velocity_deg_s() const {
  if (readings_.size() < 2) return 0.0;
  // Least squares on times relative to the first reading (seconds), for precision.
  const clock::Nanos t0 = readings_.front().first;
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (const auto& [t_ns, y] : readings_) {
    const double t = static_cast<double>(t_ns - t0) / 1e9;
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  const double n = static_cast<double>(readings_.size());
  const double den = n * stt - st * st;
  if (den <= 0.0) return 0.0;
  return (n * sty - st * sy) / den;
}

}  // namespace sigtrack::motor

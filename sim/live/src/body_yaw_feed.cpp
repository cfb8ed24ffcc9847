#include "sigtrack/sim/body_yaw_feed.hpp"

#include <algorithm>
#include <cmath>

#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::sim {

BodyYawFeed::BodyYawFeed(BodyYawFeedOptions options) : options_(options) {
  options_.max_samples = std::max<std::size_t>(options_.max_samples, 2);
  options_.max_extrapolation_s = std::max(options_.max_extrapolation_s, 0.0);
}

void BodyYawFeed::update(const MotorSample& sample) {
  const std::lock_guard lock(mutex_);
  const auto later =
      std::lower_bound(samples_.begin(), samples_.end(), sample.capture_time_ns,
                       [](const MotorSample& s, clock::Nanos t) { return s.capture_time_ns < t; });
  if (later != samples_.end() && later->capture_time_ns == sample.capture_time_ns) {
    *later = sample;
  } else {
    samples_.insert(later, sample);
  }
  while (samples_.size() > options_.max_samples) samples_.pop_front();
}

bool BodyYawFeed::has_motor_state() const {
  const std::lock_guard lock(mutex_);
  return !samples_.empty();
}

std::size_t BodyYawFeed::size() const {
  const std::lock_guard lock(mutex_);
  return samples_.size();
}

std::optional<BodyMotion> BodyYawFeed::motion_at(clock::Nanos t) const {
  const std::lock_guard lock(mutex_);
  if (samples_.empty()) return std::nullopt;
  const MotorSample& oldest = samples_.front();
  const MotorSample& newest = samples_.back();
  if (t <= oldest.capture_time_ns) return BodyMotion{oldest.yaw_deg, 0.0};
  if (t >= newest.capture_time_ns) {
    const double dt_s = static_cast<double>(t - newest.capture_time_ns) / clock::kNanosPerSecond;
    const bool within = dt_s <= options_.max_extrapolation_s;
    const double moved_s = std::min(dt_s, options_.max_extrapolation_s);
    return BodyMotion{newest.yaw_deg + newest.velocity_deg_s * moved_s,
                      within ? newest.velocity_deg_s : 0.0};
  }
  const auto b = std::upper_bound(
      samples_.begin(), samples_.end(), t,
      [](clock::Nanos time, const MotorSample& s) { return time < s.capture_time_ns; });
  const auto a = b - 1;
  const double f = static_cast<double>(t - a->capture_time_ns) /
                   static_cast<double>(b->capture_time_ns - a->capture_time_ns);
  return BodyMotion{a->yaw_deg + f * geometry::angle_diff_deg(b->yaw_deg, a->yaw_deg),
                    a->velocity_deg_s + f * (b->velocity_deg_s - a->velocity_deg_s)};
}

std::optional<double> BodyYawFeed::yaw_at(clock::Nanos t) const {
  const auto m = motion_at(t);
  if (!m) return std::nullopt;
  return m->yaw_deg;
}

std::optional<MotorSample> motor_sample(const v1::MotorState& state) {
  if (state.mode() == v1::MOTOR_ERROR) return std::nullopt;
  if (!std::isfinite(state.body_yaw_deg()) || !std::isfinite(state.velocity_deg_s()))
    return std::nullopt;
  return MotorSample{state.header().capture_time_ns(), state.body_yaw_deg(),
                     state.velocity_deg_s()};
}

bool update_from_motor_state(BodyYawFeed& feed, const v1::MotorState& state) {
  const auto sample = motor_sample(state);
  if (!sample) return false;
  feed.update(*sample);
  return true;
}

}  // namespace sigtrack::sim

#include "sigtrack/motor/profile.hpp"

#include <algorithm>
#include <cmath>

namespace sigtrack::motor {

TrapezoidalProfile::TrapezoidalProfile(ProfileLimits limits) : limits_(limits) {}

void TrapezoidalProfile::reset(double position_deg, double velocity_deg_s) {
  position_deg_ = position_deg;
  velocity_deg_s_ =
      std::clamp(velocity_deg_s, -limits_.max_velocity_deg_s, limits_.max_velocity_deg_s);
  acceleration_deg_s2_ = 0.0;
  goal_deg_ = position_deg;
}

void TrapezoidalProfile::stop() {
  const double v = velocity_deg_s_;
  goal_deg_ = position_deg_ + std::copysign(v * v / (2.0 * limits_.max_acceleration_deg_s2), v);
}

void TrapezoidalProfile::step(double dt_s) {
  if (dt_s <= 0.0) return;
  const double a = limits_.max_acceleration_deg_s2;
  const double e = goal_deg_ - position_deg_;
  // The fastest speed from which discrete braking (velocity falling by a*dt per step, position
  // advanced by the new velocity) still stops at the goal: distance v^2/(2a) + v*dt/2 = |e|.
  const double v_brake =
      0.5 * (-a * dt_s + std::sqrt(a * a * dt_s * dt_s + 8.0 * a * std::fabs(e)));
  const double v_wanted = std::copysign(std::min(limits_.max_velocity_deg_s, v_brake), e);
  const double dv = std::clamp(v_wanted - velocity_deg_s_, -a * dt_s, a * dt_s);
  const double v_new = velocity_deg_s_ + dv;
  const double next = position_deg_ + v_new * dt_s;
  // Arriving (or about to pass the goal) within one step's velocity change: stop on the goal.
  const bool passes = (goal_deg_ - next) * e <= 0.0;
  if (passes && std::fabs(velocity_deg_s_) <= a * dt_s * (1.0 + 1e-9)) {
    acceleration_deg_s2_ = -velocity_deg_s_ / dt_s;
    position_deg_ = goal_deg_;
    velocity_deg_s_ = 0.0;
    return;
  }
  acceleration_deg_s2_ = dv / dt_s;
  velocity_deg_s_ = v_new;
  position_deg_ = next;
}

}  // namespace sigtrack::motor

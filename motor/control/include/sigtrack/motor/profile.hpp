#pragma once
// A trapezoidal velocity profile: the setpoint moves to the goal with at most the configured
// velocity and acceleration, so a new target is a smooth turn rather than a step (issue 9: "a
// smooth profile, not a jump"). Stepped in discrete time; the braking rule accounts for the step so
// that the setpoint stops on the goal without overshooting it.

namespace sigtrack::motor {

struct ProfileLimits {
  double max_velocity_deg_s = 120.0;
  double max_acceleration_deg_s2 = 600.0;
};

class TrapezoidalProfile {
 public:
  explicit TrapezoidalProfile(ProfileLimits limits = {});

  // Puts the setpoint at `position_deg` moving at `velocity_deg_s`, goal = position.
  void reset(double position_deg, double velocity_deg_s = 0.0);
  void set_goal(double goal_deg) { goal_deg_ = goal_deg; }
  // The goal becomes where braking at full deceleration from now ends: a smooth stop.
  void stop();
  // Advances by dt_s (> 0).
  void step(double dt_s);

  double position_deg() const { return position_deg_; }
  double velocity_deg_s() const { return velocity_deg_s_; }
  // Acceleration used by the last step (for acceleration feed-forward).
  double acceleration_deg_s2() const { return acceleration_deg_s2_; }
  double goal_deg() const { return goal_deg_; }
  bool at_goal() const { return position_deg_ == goal_deg_ && velocity_deg_s_ == 0.0; }
  const ProfileLimits& limits() const { return limits_; }

 private:
  ProfileLimits limits_;
  double position_deg_ = 0.0;
  double velocity_deg_s_ = 0.0;
  double acceleration_deg_s2_ = 0.0;
  double goal_deg_ = 0.0;
};

}  // namespace sigtrack::motor

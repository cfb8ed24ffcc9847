// The trapezoidal profile: velocity and acceleration limits, arrival on the goal, durations
// against the hand-computed trapezoid and triangle, smooth stop.
#include <gtest/gtest.h>

#include <cmath>

#include "sigtrack/motor/profile.hpp"

namespace sigtrack::motor {
namespace {

constexpr double kDt = 0.005;  // the shipped control period
constexpr ProfileLimits kLimits{150.0, 800.0};

struct Run {
  double duration_s = 0;
  double max_velocity = 0;
  double max_acceleration = 0;
  double max_position = -1e9;
  double min_position = 1e9;
};

Run run_to(TrapezoidalProfile& p, double goal) {
  p.set_goal(goal);
  Run r;
  double prev_v = p.velocity_deg_s();
  for (int i = 0; i < 100000 && !p.at_goal(); ++i) {
    p.step(kDt);
    r.duration_s += kDt;
    r.max_velocity = std::max(r.max_velocity, std::fabs(p.velocity_deg_s()));
    // The acceleration the setpoint really had (including the final stop on the goal).
    r.max_acceleration = std::max(r.max_acceleration, std::fabs(p.velocity_deg_s() - prev_v) / kDt);
    prev_v = p.velocity_deg_s();
    r.max_position = std::max(r.max_position, p.position_deg());
    r.min_position = std::min(r.min_position, p.position_deg());
  }
  return r;
}

TEST(TrapezoidalProfile, ALongMoveIsATrapezoidWithinTheLimits) {
  TrapezoidalProfile p(kLimits);
  p.reset(0.0);
  const auto r = run_to(p, 60.0);
  EXPECT_TRUE(p.at_goal());
  EXPECT_DOUBLE_EQ(p.position_deg(), 60.0);
  EXPECT_LE(r.max_velocity, kLimits.max_velocity_deg_s + 1e-9);
  EXPECT_LE(r.max_acceleration, kLimits.max_acceleration_deg_s2 * (1 + 1e-9));
  EXPECT_DOUBLE_EQ(r.max_velocity, 150.0);  // it cruises
  // Trapezoid by hand: T = d/v + v/a = 60/150 + 150/800 = 0.5875 s; the discrete braking rule
  // may add a couple of periods.
  EXPECT_NEAR(r.duration_s, 0.5875, 3 * kDt);
  // No overshoot beyond the discrete braking rule's rounding (5e-3 deg: far below the 0.073 deg
  // of one ADC count, so invisible to the controller).
  EXPECT_LE(r.max_position, 60.0 + 5e-3);
}

TEST(TrapezoidalProfile, AShortMoveIsATriangle) {
  TrapezoidalProfile p(kLimits);
  p.reset(10.0);
  const auto r = run_to(p, 9.0);  // 1 deg backwards
  EXPECT_DOUBLE_EQ(p.position_deg(), 9.0);
  // Triangle: peak sqrt(a d) = sqrt(800) = 28.3 deg/s, T = 2 sqrt(d/a) = 0.0707 s.
  EXPECT_LE(r.max_velocity, std::sqrt(800.0) + 1e-9);
  EXPECT_GT(r.max_velocity, 0.8 * std::sqrt(800.0));
  EXPECT_NEAR(r.duration_s, 0.0707, 3 * kDt);
  EXPECT_GE(r.min_position, 9.0 - 2e-3);
  EXPECT_LE(r.max_acceleration, kLimits.max_acceleration_deg_s2 * (1 + 1e-9));
}

TEST(TrapezoidalProfile, AReversedGoalMidTurnKeepsTheAccelerationLimit) {
  TrapezoidalProfile p(kLimits);
  p.reset(0.0);
  p.set_goal(60.0);
  for (int i = 0; i < 60; ++i) p.step(kDt);  // 0.3 s: cruising at 150 deg/s
  ASSERT_DOUBLE_EQ(p.velocity_deg_s(), 150.0);
  const double turn_at = p.position_deg();
  const auto r = run_to(p, -30.0);
  EXPECT_DOUBLE_EQ(p.position_deg(), -30.0);
  EXPECT_LE(r.max_acceleration, kLimits.max_acceleration_deg_s2 * (1 + 1e-9));
  // It cannot reverse at once: it first brakes over v^2/(2a) = 14.06 deg past where it was.
  EXPECT_NEAR(r.max_position, turn_at + 150.0 * 150.0 / 1600.0, 150.0 * kDt);
}

TEST(TrapezoidalProfile, StopBrakesAtFullDecelerationAndHolds) {
  TrapezoidalProfile p(kLimits);
  p.reset(0.0);
  p.set_goal(80.0);
  for (int i = 0; i < 40; ++i) p.step(kDt);
  const double v = p.velocity_deg_s();
  const double x = p.position_deg();
  ASSERT_GT(v, 100.0);
  p.stop();
  EXPECT_DOUBLE_EQ(p.goal_deg(), x + v * v / 1600.0);
  const auto r = run_to(p, p.goal_deg());
  EXPECT_TRUE(p.at_goal());
  EXPECT_LT(p.position_deg(), 80.0);
  EXPECT_LE(r.max_acceleration, kLimits.max_acceleration_deg_s2 * (1 + 1e-9));
  EXPECT_NEAR(r.duration_s, v / 800.0, 2 * kDt);
}

}  // namespace
}  // namespace sigtrack::motor

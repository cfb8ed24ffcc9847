// Body yaw at an event's time from the motor states (paper 2 §3.5: "synchronization interpolates
// a motor event by linear regression"); extrapolation within a bound, else flagged.
#include <gtest/gtest.h>

#include "sigtrack/association/body_yaw.hpp"

namespace sigtrack::association {
namespace {

Nanos ms(double v) { return ms_to_ns(v); }

TEST(BodyYaw, BracketedIsTheLineThroughTheNeighbours) {
  BodyYawEstimator y;
  y.add(ms(0), 10.0);
  y.add(ms(100), 20.0);
  y.add(ms(200), 20.0);
  const auto a = y.at(ms(40));
  EXPECT_TRUE(a.bracketed);
  EXPECT_FALSE(a.flagged);
  EXPECT_NEAR(a.yaw_deg, 14.0, 1e-9);
  EXPECT_NEAR(y.at(ms(150)).yaw_deg, 20.0, 1e-9);
  EXPECT_NEAR(y.at(ms(100)).yaw_deg, 20.0, 1e-9);  // exactly on a state
}

TEST(BodyYaw, RegressionOverMoreStatesSmoothsANoisyReading) {
  MotorSettings m;
  m.regression_states_each_side = 2;
  BodyYawEstimator y(m);
  // yaw = 10 t(s) with +-1 deg alternating noise at 0,100,200,300 ms.
  y.add(ms(0), 0.0 + 1.0);
  y.add(ms(100), 1.0 - 1.0);
  y.add(ms(200), 2.0 + 1.0);
  y.add(ms(300), 3.0 - 1.0);
  // Least squares through (0,1) (0.1,0) (0.2,3) (0.3,2) at t=0.15 s: the mean, 1.5 deg.
  EXPECT_NEAR(y.at(ms(150)).yaw_deg, 1.5, 1e-9);
}

TEST(BodyYaw, ExtrapolatesWithinTheBoundThenFlags) {
  MotorSettings m;
  m.max_extrapolation_ms = 200;
  BodyYawEstimator y(m);
  y.add(ms(0), 0.0);
  y.add(ms(100), 5.0);            // 50 deg/s
  const auto in = y.at(ms(290));  // 190 ms past the last state: extrapolated
  EXPECT_FALSE(in.bracketed);
  EXPECT_FALSE(in.flagged);
  EXPECT_NEAR(in.yaw_deg, 14.5, 1e-9);
  const auto out = y.at(ms(310));  // 210 ms past: last yaw, flagged
  EXPECT_TRUE(out.flagged);
  EXPECT_NEAR(out.yaw_deg, 5.0, 1e-9);
  EXPECT_TRUE(y.at(ms(-10)).flagged);  // before the first state
  BodyYawEstimator empty;
  EXPECT_TRUE(empty.at(0).flagged);
}

TEST(BodyYaw, TurningThrough180StaysOneLine) {
  BodyYawEstimator y;
  y.add(ms(0), 170.0);
  y.add(ms(100), -170.0);  // +20 deg, not -340
  EXPECT_NEAR(y.at(ms(50)).yaw_deg, 180.0, 1e-9);
  EXPECT_NEAR(y.at(ms(75)).yaw_deg, -175.0, 1e-9);
}

TEST(BodyYaw, OutOfOrderStatesAreSorted) {
  BodyYawEstimator y;
  y.add(ms(200), 20.0);
  y.add(ms(0), 0.0);
  y.add(ms(100), 10.0);
  EXPECT_NEAR(y.at(ms(150)).yaw_deg, 15.0, 1e-9);
}

}  // namespace
}  // namespace sigtrack::association

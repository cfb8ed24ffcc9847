#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sigtrack/motor/velocity_estimator.hpp"

namespace sigtrack::motor {
namespace {

constexpr clock::Nanos kPeriodNs = 5'000'000;  // config/motor.yaml control.period_ms

TEST(VelocityEstimator, SlopeOfARampIsItsVelocity) {
  VelocityEstimator v(200.0);
  EXPECT_EQ(v.velocity_deg_s(), 0.0);  // nothing yet
  for (int i = 0; i < 100; ++i) v.add(i * kPeriodNs, 10.0 + 30.0 * i * 0.005);
  EXPECT_NEAR(v.velocity_deg_s(), 30.0, 1e-9);  // exact data: only rounding
}

TEST(VelocityEstimator, QuietAtRestWithPotentiometerNoise) {
  // 1 mV of wiper noise is 0.09 deg (config/motor.yaml); theory gives a slope sigma of
  // 0.09 * sqrt(12 / (40 * 0.2^2)) = 0.25 deg/s over 200 ms. sig-sound calls the body moving
  // above 1 deg/s: at rest that must (almost) never happen.
  VelocityEstimator v(200.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.09);
  std::vector<double> out;
  for (int i = 0; i < 4000; ++i) {
    v.add(i * kPeriodNs, 25.0 + noise(rng));
    if (i >= 40) out.push_back(std::abs(v.velocity_deg_s()));
  }
  double ss = 0;
  for (double x : out) ss += x * x;
  const double rms = std::sqrt(ss / static_cast<double>(out.size()));
  EXPECT_GT(rms, 0.15);  // the noise is there (the estimate is not just zero) ...
  EXPECT_LT(rms, 0.35);  // ... at the theory's 0.25 deg/s, 40 % margin for a finite sample
  std::sort(out.begin(), out.end());
  EXPECT_LT(out[out.size() * 99 / 100], 1.0);
}

TEST(VelocityEstimator, FollowsAStartWithinTheWindow) {
  VelocityEstimator v(200.0);
  for (int i = 0; i < 40; ++i) v.add(i * kPeriodNs, 0.0);
  // The body starts at 60 deg/s; after one full window the estimate is the new velocity.
  double yaw = 0.0;
  for (int i = 40; i < 81; ++i) {
    v.add(i * kPeriodNs, yaw);
    yaw += 60.0 * 0.005;
  }
  EXPECT_NEAR(v.velocity_deg_s(), 60.0, 1e-6);
}

TEST(VelocityEstimator, AClockThatGoesBackStartsOver) {
  VelocityEstimator v(200.0);
  v.add(10 * kPeriodNs, 0.0);
  v.add(11 * kPeriodNs, 1.0);
  v.add(2 * kPeriodNs, 50.0);  // earlier than the last: a restarted clock
  EXPECT_EQ(v.velocity_deg_s(), 0.0);
}

}  // namespace
}  // namespace sigtrack::motor

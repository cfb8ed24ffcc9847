// Motor noise while the body turns, and the inner body microphones.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "audio_test_util.hpp"
#include "sigtrack/sim/motor_noise.hpp"

namespace sigtrack::sim {
namespace {

constexpr int kFs = 48000;

StereoSignal silence(std::size_t n) {
  StereoSignal s;
  s.left.assign(n, 0.0F);
  s.right.assign(n, 0.0F);
  return s;
}

double rms(const std::vector<float>& x) { return std::sqrt(test::energy(x) / x.size()); }

// Power of x at frequency f (one DFT bin, Hann window).
double power_at(const std::vector<float>& x, double f) {
  std::complex<double> acc;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * n / x.size());
    acc += w * x[n] * std::polar(1.0, -2.0 * std::numbers::pi * f * n / kFs);
  }
  return std::norm(acc);
}

TEST(MotorNoise, StillBodyAddsNothing) {
  StereoSignal ears = silence(kFs / 10);
  ears.left[100] = 0.5F;
  ears.right[100] = 0.3F;
  const StereoSignal before = ears;
  MotorNoiseOptions options;
  options.yaw_rate_deg_s_at = [](double) { return 0.0; };
  const BodyMicSignals inner = add_motor_noise(ears, options);
  EXPECT_EQ(ears.left, before.left);
  EXPECT_EQ(ears.right, before.right);
  // The inner mics hear the world through the cover only: 0.1 x the ears' mean (0.4).
  EXPECT_FLOAT_EQ(inner.inner_left[100], 0.04F);
  EXPECT_FLOAT_EQ(inner.inner_right[100], 0.04F);
}

TEST(MotorNoise, LevelsAtFullAndHalfSpeed) {
  for (double rate : {60.0, -30.0}) {
    StereoSignal ears = silence(kFs);
    MotorNoiseOptions options;
    options.yaw_rate_deg_s_at = [rate](double) { return rate; };
    const BodyMicSignals inner = add_motor_noise(ears, options);
    const double speed = std::abs(rate) / options.full_speed_deg_s;  // 1 or 0.5
    // 5 %: the broadband half of the power is Gaussian noise; over 48000 samples its RMS
    // estimate varies by ~0.3 %, and the delayed copies drop at most 11 samples.
    EXPECT_NEAR(rms(ears.left), speed * options.ear_rms, 0.05 * speed * options.ear_rms);
    EXPECT_NEAR(rms(ears.right), speed * options.ear_rms, 0.05 * speed * options.ear_rms);
    EXPECT_NEAR(rms(inner.inner_left), speed * options.inner_rms, 0.05 * speed * options.inner_rms);
    EXPECT_NEAR(rms(inner.inner_right), speed * options.inner_rms,
                0.05 * speed * options.inner_rms);
  }
}

TEST(MotorNoise, WhinePitchFollowsTheSpeed) {
  MotorNoiseOptions options;  // 600 Hz at 60 deg/s
  options.yaw_rate_deg_s_at = [](double) { return 30.0; };
  const auto half = motor_noise(kFs / 2, kFs, options);
  // At half speed the fundamental is at 300 Hz (harmonics 600, 900): 300 Hz far above 450 Hz,
  // where neither the whine nor its harmonics are.
  EXPECT_GT(power_at(half, 300.0), 100.0 * power_at(half, 450.0));
  options.yaw_rate_deg_s_at = [](double) { return 60.0; };
  const auto full = motor_noise(kFs / 2, kFs, options);
  EXPECT_GT(power_at(full, 600.0), 100.0 * power_at(full, 450.0));
  EXPECT_GT(power_at(full, 600.0), 100.0 * power_at(full, 300.0));
}

TEST(MotorNoise, SameSeedSameNoise) {
  MotorNoiseOptions options;
  options.yaw_rate_deg_s_at = [](double t) { return 60.0 * std::sin(t); };
  options.seed = 3;
  const auto a = motor_noise(kFs / 4, kFs, options);
  const auto b = motor_noise(kFs / 4, kFs, options);
  EXPECT_EQ(a, b);
  options.seed = 4;
  EXPECT_NE(a, motor_noise(kFs / 4, kFs, options));
}

}  // namespace
}  // namespace sigtrack::sim

// The two-channel motor-noise templates (issue 4 step 6, motor_noise_templates.hpp): one motor
// spectrum per band of the body's speed, so that a motor that runs at 40 deg/s and then at
// 120 deg/s is recognised at each speed from its own template, not from the last speed's.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sigtrack/audition/motor_noise_templates.hpp"

namespace sigtrack::audition {
namespace {

constexpr double kHop_s = 0.03;  // node.cycle_ms
constexpr int kBins = 64;

// A motor spectrum: a floor of 1 with a whine at bin `whine` of power `level`.
std::vector<double> motor(int whine, double level) {
  std::vector<double> p(kBins, 1.0);
  p[static_cast<std::size_t>(whine)] = level;
  return p;
}

MotorNoiseTemplatesConfig shipped() {
  MotorNoiseTemplatesConfig c;  // config/sound.yaml: margin 6 dB, 300 ms, 20 deg/s bands
  c.margin_db = 6.0;
  c.time_constant_ms = 300.0;
  c.band_deg_s = 20.0;
  return c;
}

TEST(MotorNoiseTemplates, SpeedsFallInBandsOfTheConfiguredWidth) {
  const MotorNoiseTemplates t(shipped(), kHop_s);
  EXPECT_EQ(t.band_of(0.0), 0u);
  EXPECT_EQ(t.band_of(19.9), 0u);
  EXPECT_EQ(t.band_of(20.1), 1u);
  EXPECT_EQ(t.band_of(-45.0), 2u);  // the speed's size: turning left or right sounds the same
  EXPECT_EQ(t.band_of(1e6), t.band_of(400.0));  // beyond max_speed_deg_s: the last band
  auto one = shipped();
  one.band_deg_s = 0.0;  // one template for every speed
  const MotorNoiseTemplates single(one, kHop_s);
  EXPECT_EQ(single.band_of(5.0), single.band_of(150.0));
}

// Each speed keeps its own whine: learned at 120 deg/s (whine at bin 50), then at 40 deg/s (bin
// 20), each whine is the motor's at its own speed, and bin 50's whine is not the motor's at
// 40 deg/s, where that bin holds the floor only. With one template for every speed, 30 frames
// (0.9 s) at 40 deg/s have made the 120 deg/s whine fall to 1 + 99 e^{-3} = 5.9 (under its
// 100 / 4), and have raised bin 20 only by beta per frame (1.095^30 = 15, under 100 / 4): both
// whines then pass as peaks.
TEST(MotorNoiseTemplates, EachSpeedKeepsItsOwnWhine) {
  for (const double band : {20.0, 0.0}) {
    auto c = shipped();
    c.band_deg_s = band;
    MotorNoiseTemplates t(c, kHop_s);
    for (int i = 0; i < 30; ++i) t.learn(motor(50, 100.0), 120.0);
    for (int i = 0; i < 30; ++i) t.learn(motor(20, 100.0), 40.0);
    if (band > 0.0) {
      EXPECT_TRUE(t.explains(20, 100.0, 40.0));
      EXPECT_TRUE(t.explains(50, 100.0, 120.0));
      EXPECT_FALSE(t.explains(50, 100.0, 40.0));
      EXPECT_EQ(t.learned_bands(), 2u);
    } else {
      EXPECT_FALSE(t.explains(20, 100.0, 40.0));
      EXPECT_FALSE(t.explains(50, 100.0, 120.0));
      EXPECT_EQ(t.learned_bands(), 1u);
    }
  }
}

// A talker's partial over the motor: 6 dB over the template (margin 6 dB) at 3.9 dB is the
// motor's, at 6.2 dB it is not; and a partial that stays up does not teach the template its
// level (frames above margin x template only raise it by beta per frame, the running mean's rate).
TEST(MotorNoiseTemplates, APeakMustBeatTheTemplateByTheMargin) {
  MotorNoiseTemplates t(shipped(), kHop_s);
  for (int i = 0; i < 50; ++i) t.learn(motor(20, 10.0), 60.0);
  EXPECT_NEAR(t.power(30, 60.0), 1.0, 1e-9);
  EXPECT_TRUE(t.explains(30, std::pow(10.0, 0.39), 60.0));
  EXPECT_FALSE(t.explains(30, std::pow(10.0, 0.62), 60.0));
  auto with_talker = motor(20, 10.0);
  with_talker[30] = 1000.0;  // 30 dB over the motor, 10 frames
  for (int i = 0; i < 10; ++i) t.learn(with_talker, 60.0);
  const double beta = 1.0 - std::exp(-kHop_s / 0.3);
  EXPECT_NEAR(t.power(30, 60.0), std::pow(1.0 + beta, 10), 1e-9);
  EXPECT_FALSE(t.explains(30, 1000.0, 60.0));
}

TEST(MotorNoiseTemplates, ABandNeverLearnedExplainsNothing) {
  MotorNoiseTemplates t(shipped(), kHop_s);
  t.learn(motor(20, 10.0), 30.0);
  EXPECT_TRUE(t.explains(20, 10.0, 30.0));  // its first frame is taken whole for the motor
  EXPECT_FALSE(t.explains(20, 10.0, 90.0));
  EXPECT_EQ(t.power(20, 90.0), 0.0);
  EXPECT_FALSE(t.explains(-1, 10.0, 30.0));
  EXPECT_FALSE(t.explains(kBins, 10.0, 30.0));
}

TEST(MotorNoiseTemplates, BadSettingsAreRefused) {
  auto c = shipped();
  c.time_constant_ms = 0.0;
  EXPECT_THROW(MotorNoiseTemplates(c, kHop_s), std::invalid_argument);
  EXPECT_THROW(MotorNoiseTemplates(shipped(), 0.0), std::invalid_argument);
  c = shipped();
  c.band_deg_s = -1.0;
  EXPECT_THROW(MotorNoiseTemplates(c, kHop_s), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::audition

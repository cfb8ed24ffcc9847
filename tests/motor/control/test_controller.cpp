// The position controller with hand-made readings (no plant): command rate limiting, yaw limits,
// the watchdog, lost and out-of-range potentiometer, the config reader's errors.
#include <gtest/gtest.h>

#include <cmath>

#include "sigtrack/motor/control_config.hpp"
#include "sigtrack/motor/controller.hpp"

namespace sigtrack::motor {
namespace {

constexpr clock::Nanos kMs = clock::kNanosPerMilli;

ControllerConfig test_config() {
  ControllerConfig c;  // the struct's defaults: +-90 deg, 20 ms rate limit, 500 ms watchdog
  c.profile = {150.0, 800.0};
  return c;
}

MotorReading at(const ControllerConfig& c, double yaw_deg, clock::Nanos t) {
  MotorReading r;
  r.time_ns = t;
  r.valid = true;
  r.potentiometer_v = c.potentiometer.volts(yaw_deg);
  return r;
}

TEST(PositionController, IdleUntilTheFirstCommandWithThePwmOff) {
  const auto c = test_config();
  PositionController pc(c);
  const auto& o = pc.step(at(c, 5.0, 0));
  EXPECT_EQ(o.mode, ControlMode::kIdle);
  EXPECT_FALSE(o.pwm.enabled);
  EXPECT_NEAR(o.yaw_deg, 5.0, 1e-9);
}

TEST(PositionController, CommandsFasterThanTheRateLimitAreDeferredLatestWins) {
  const auto c = test_config();  // min_command_interval_ms = 20
  PositionController pc(c);
  pc.step(at(c, 0.0, 0));
  EXPECT_EQ(pc.command(10.0, 1 * kMs), CommandResult::kApplied);
  EXPECT_EQ(pc.command(20.0, 5 * kMs), CommandResult::kDeferred);
  EXPECT_EQ(pc.command(30.0, 10 * kMs), CommandResult::kDeferred);
  pc.step(at(c, 0.0, 15 * kMs));
  EXPECT_DOUBLE_EQ(pc.profile().goal_deg(), 10.0);  // 14 ms after the first: not yet
  pc.step(at(c, 0.0, 21 * kMs));
  EXPECT_DOUBLE_EQ(pc.profile().goal_deg(), 30.0);  // 20 ms passed: the latest, 20 was skipped
  EXPECT_EQ(pc.stats().commands_applied, 2u);
  EXPECT_EQ(pc.stats().commands_deferred, 2u);
  EXPECT_EQ(pc.stats().commands_superseded, 1u);
  // 25 ms after the last applied one a command goes straight through.
  EXPECT_EQ(pc.command(-5.0, 46 * kMs), CommandResult::kApplied);
}

TEST(PositionController, TargetsBeyondTheLimitsAreClampedAndNeverPushedPast) {
  const auto c = test_config();
  PositionController pc(c);
  pc.step(at(c, 89.0, 0));
  pc.command(170.0, 0);
  const auto& o = pc.step(at(c, 89.0, 5 * kMs));
  EXPECT_DOUBLE_EQ(o.target_deg, 90.0);
  EXPECT_EQ(pc.stats().commands_clamped, 1u);
  // At the limit (the body overshot to 90.5): no duty towards the outside, whatever the PID says.
  for (int i = 2; i < 200; ++i) {
    const auto& s = pc.step(at(c, 90.5, i * 5 * kMs));
    ASSERT_LE(s.pwm.duty, 0.0) << "step " << i;
  }
}

TEST(PositionController, NoCommandForTheWatchdogTimeBrakesAndHolds) {
  const auto c = test_config();  // watchdog 500 ms
  PositionController pc(c);
  pc.step(at(c, 0.0, 0));
  pc.command(80.0, 0);
  clock::Nanos t = 0;
  // The body follows the setpoint exactly (a perfect plant) for 500 ms: still tracking.
  double yaw = 0.0;
  for (t = 5 * kMs; t <= 500 * kMs; t += 5 * kMs) {
    const auto& o = pc.step(at(c, yaw, t));
    ASSERT_EQ(o.mode, ControlMode::kTracking) << t;
    yaw = o.setpoint_deg;
  }
  const double v = pc.profile().velocity_deg_s();
  const double x = pc.profile().position_deg();
  ASSERT_GT(v, 0.0);
  const auto& held = pc.step(at(c, yaw, t));
  EXPECT_EQ(held.mode, ControlMode::kHolding);
  EXPECT_EQ(pc.stats().watchdog_holds, 1u);
  // Holds where braking at full deceleration ends, short of the commanded 80 deg (the profile
  // stepped once more after stop(): within one period of travel).
  EXPECT_NEAR(held.target_deg, x + v * v / (2 * 800.0), v * 0.005);
  EXPECT_LT(held.target_deg, 80.0);
  // A new command resumes tracking.
  pc.command(0.0, t + 5 * kMs);
  EXPECT_EQ(pc.step(at(c, yaw, t + 10 * kMs)).mode, ControlMode::kTracking);
}

TEST(PositionController, ALostPotentiometerTurnsThePwmOffUntilAGoodReadingAndANewCommand) {
  const auto c = test_config();
  PositionController pc(c);
  pc.step(at(c, 0.0, 0));
  pc.command(30.0, 0);
  ASSERT_TRUE(pc.step(at(c, 0.0, 5 * kMs)).pwm.enabled);
  MotorReading lost;
  lost.time_ns = 10 * kMs;
  lost.error = "cannot read in_voltage0_raw";
  const auto& o = pc.step(lost);
  EXPECT_EQ(o.mode, ControlMode::kError);
  EXPECT_FALSE(o.pwm.enabled);
  EXPECT_EQ(o.pwm.duty, 0.0);
  EXPECT_EQ(o.error, "cannot read in_voltage0_raw");
  // Good again, but no command since: still off.
  const auto& still = pc.step(at(c, 0.0, 15 * kMs));
  EXPECT_EQ(still.mode, ControlMode::kError);
  EXPECT_FALSE(still.pwm.enabled);
  pc.command(30.0, 20 * kMs);
  const auto& back = pc.step(at(c, 0.0, 25 * kMs));
  EXPECT_EQ(back.mode, ControlMode::kTracking);
  EXPECT_TRUE(back.pwm.enabled);
  EXPECT_EQ(pc.stats().sensor_errors, 1u);
}

TEST(PositionController, RailVoltsOrAYawFarPastTheLimitsAreErrors) {
  const auto c = test_config();  // valid 0.05..3.25 V; limits +-90 deg, margin 10 deg
  PositionController pc(c);
  pc.command(0.0, 0);
  MotorReading rail = at(c, 0.0, 5 * kMs);
  rail.potentiometer_v = 0.0;  // wiper wire broken: the ADC reads ground
  const auto& o = pc.step(rail);
  EXPECT_EQ(o.mode, ControlMode::kError);
  EXPECT_FALSE(o.pwm.enabled);
  EXPECT_NE(o.error.find("valid band"), std::string::npos) << o.error;
  // 101 deg = 2.761 V: a believable voltage, an impossible yaw.
  PositionController pc2(c);
  pc2.command(0.0, 0);
  const auto& o2 = pc2.step(at(c, 101.0, 5 * kMs));
  EXPECT_EQ(o2.mode, ControlMode::kError);
  EXPECT_NE(o2.error.find("beyond the limits"), std::string::npos) << o2.error;
  // 99 deg is within the margin: not an error (the controller drives it back).
  PositionController pc3(c);
  pc3.command(0.0, 0);
  pc3.step(at(c, 99.0, 0));
  const auto& o3 = pc3.step(at(c, 99.0, 5 * kMs));
  EXPECT_EQ(o3.mode, ControlMode::kTracking);
  EXPECT_LT(o3.pwm.duty, 0.0);
}

TEST(ControlConfig, ErrorsNameTheFileLineAndKey) {
  auto doc = config::load_config_string(R"(motor:
  limits: {min_yaw_deg: 10, max_yaw_deg: -10, out_of_range_margin_deg: 5}
)",
                                        "motor-test.yaml");
  try {
    load_control_config(doc.root().section("motor"));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.file(), "motor-test.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "motor.limits.max_yaw_deg");
  }
  auto missing = config::load_config_string(R"(motor:
  limits: {min_yaw_deg: -10, max_yaw_deg: 10, out_of_range_margin_deg: 5}
  potentiometer: {volts_at_zero_deg: 1.65, volts_per_deg: 0.011, min_valid_v: 0.05}
)",
                                            "motor-test.yaml");
  try {
    load_control_config(missing.root().section("motor"));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "motor.potentiometer.max_valid_v");
    EXPECT_NE(std::string(e.what()).find("motor-test.yaml:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigtrack::motor

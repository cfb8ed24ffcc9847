// The motor-noise gate (issue 4 step 6, active audition): when does sig-sound take the motor as
// running? A motor that reports its drive (sig-motor: modes idle, tracking, holding) runs while
// its PWM duty is above audition.motor_noise.driven_above_pwm_duty, whatever its velocity reads:
// at rest a potentiometer's derivative reads noise (the demo's log of 2026-12-13 showed +-5 to
// 9 deg/s at pwm 0, above the 1 deg/s velocity threshold, so every frame counted as "moving").
// A replayed body yaw (MOTOR_REPLAY, or no mode) carries no drive: its velocity decides, as
// before. A motor in MOTOR_ERROR has its PWM off.
#include <gtest/gtest.h>

#include "sigtrack/audition/audition_pipeline.hpp"

namespace sigtrack::audition {
namespace {

constexpr clock::Nanos kMs = 1'000'000;
constexpr clock::Nanos kMotorCycle = 100 * kMs;  // both papers: motor states every 100 ms

v1::MotorState state(clock::Nanos t, v1::MotorMode mode, double pwm_duty, double velocity_deg_s) {
  v1::MotorState s;
  s.mutable_header()->set_capture_time_ns(t);
  s.set_mode(mode);
  s.set_pwm_duty(pwm_duty);
  s.set_velocity_deg_s(velocity_deg_s);
  s.set_body_yaw_deg(30.0);
  return s;
}

// Potentiometer noise at rest: +-5 deg/s alternating (the demo log's size), 5 x the velocity
// threshold of config/sound.yaml.
double noisy_velocity(int k) { return k % 2 == 0 ? 5.0 : -5.0; }

class MotorGate : public ::testing::Test {
 protected:
  MotorGate() : pipeline_(config(), sources::AudioFormat{48000, 2}) {}
  static AuditionConfig config() {
    AuditionConfig c;
    c.motor_noise.moving_above_deg_s = 1.0;      // config/sound.yaml
    c.motor_noise.driven_above_pwm_duty = 0.05;  // config/sound.yaml
    c.motor_noise.state_timeout_ms = 500.0;      // config/sound.yaml
    return c;
  }
  AuditionPipeline pipeline_;
};

TEST_F(MotorGate, AnUndrivenMotorIsNotRunningWhateverItsVelocityReads) {
  for (int k = 0; k <= 30; ++k)
    pipeline_.on_motor_state(state(k * kMotorCycle, v1::MOTOR_TRACKING, 0.0, noisy_velocity(k)));
  for (clock::Nanos t = 0; t <= 30 * kMotorCycle; t += 30 * kMs)
    EXPECT_FALSE(pipeline_.motor_running_at(t)) << "t = " << t / kMs << " ms";
}

TEST_F(MotorGate, IdleAndHoldingAtZeroDutyAreNotRunning) {
  pipeline_.on_motor_state(state(0, v1::MOTOR_IDLE, 0.0, 8.0));
  pipeline_.on_motor_state(state(kMotorCycle, v1::MOTOR_HOLDING, 0.0, -8.0));
  pipeline_.on_motor_state(state(2 * kMotorCycle, v1::MOTOR_HOLDING, 0.04, 3.0));  // < 0.05
  EXPECT_FALSE(pipeline_.motor_running_at(50 * kMs));
  EXPECT_FALSE(pipeline_.motor_running_at(150 * kMs));
  EXPECT_FALSE(pipeline_.motor_running_at(250 * kMs));
}

TEST_F(MotorGate, ADrivenMotorRunsFromTheStateBeforeItsFirstDrivenOneToItsLast) {
  // Driven (|duty| 0.3, either sign) from 1.0 s to 2.0 s, at rest before and after.
  for (int k = 0; k <= 30; ++k) {
    const bool driven = k >= 10 && k <= 20;
    const double duty = driven ? (k % 2 == 0 ? 0.3 : -0.3) : 0.0;
    pipeline_.on_motor_state(state(k * kMotorCycle, v1::MOTOR_TRACKING, duty, noisy_velocity(k)));
  }
  EXPECT_FALSE(pipeline_.motor_running_at(500 * kMs));
  // Between an undriven state (0.9 s) and a driven one (1.0 s): the motor may have started.
  EXPECT_TRUE(pipeline_.motor_running_at(950 * kMs));
  EXPECT_TRUE(pipeline_.motor_running_at(1500 * kMs));
  EXPECT_TRUE(pipeline_.motor_running_at(2050 * kMs));  // 2.0 s driven, 2.1 s not: may still run
  EXPECT_FALSE(pipeline_.motor_running_at(2150 * kMs));
  EXPECT_FALSE(pipeline_.motor_running_at(2600 * kMs));
}

TEST_F(MotorGate, AReplayedYawHasOnlyItsVelocity) {
  // sig-scene's motor logs: MOTOR_REPLAY, pwm 0, the exact yaw rate of the scene.
  pipeline_.on_motor_state(state(0, v1::MOTOR_REPLAY, 0.0, 0.5));
  pipeline_.on_motor_state(state(kMotorCycle, v1::MOTOR_REPLAY, 0.0, 0.5));
  pipeline_.on_motor_state(state(10 * kMotorCycle, v1::MOTOR_REPLAY, 0.0, 40.0));
  pipeline_.on_motor_state(state(11 * kMotorCycle, v1::MOTOR_MODE_UNSPECIFIED, 0.0, -40.0));
  EXPECT_FALSE(pipeline_.motor_running_at(50 * kMs));  // 0.5 deg/s < 1 deg/s
  EXPECT_TRUE(pipeline_.motor_running_at(1050 * kMs));
  EXPECT_TRUE(pipeline_.motor_running_at(1150 * kMs));
}

TEST_F(MotorGate, AMotorInErrorHasItsPwmOff) {
  pipeline_.on_motor_state(state(0, v1::MOTOR_ERROR, 0.5, 50.0));
  pipeline_.on_motor_state(state(kMotorCycle, v1::MOTOR_ERROR, 0.5, 50.0));
  EXPECT_FALSE(pipeline_.motor_running_at(50 * kMs));
}

TEST_F(MotorGate, TheVelocityOnlyCallKeepsTheVelocityRule) {
  pipeline_.on_motor_state(0, 5.0);
  pipeline_.on_motor_state(kMotorCycle, 5.0);
  pipeline_.on_motor_state(10 * kMotorCycle, 0.2);
  pipeline_.on_motor_state(11 * kMotorCycle, 0.2);
  EXPECT_TRUE(pipeline_.motor_running_at(50 * kMs));
  EXPECT_FALSE(pipeline_.motor_running_at(1050 * kMs));
}

TEST_F(MotorGate, StatesOlderThanTheTimeoutSayNothing) {
  pipeline_.on_motor_state(state(0, v1::MOTOR_TRACKING, 0.5, 60.0));
  EXPECT_TRUE(pipeline_.motor_running_at(400 * kMs));
  EXPECT_FALSE(pipeline_.motor_running_at(600 * kMs));  // 600 ms > state_timeout_ms 500
}

}  // namespace
}  // namespace sigtrack::audition

#pragma once
// The closed-loop position controller on the potentiometer reading (issue 9, "Behaviour" and
// "Safety first"). Paper 1 §3 says only that Motor Control "generates PWM signals to DC motors"
// from Focus-of-Attention's commands; what follows is today's textbook servo:
//
//   target (clamped to the yaw limits, rate limited)
//     -> trapezoidal profile (max velocity, max acceleration)         setpoint s, v_s, a_s
//     -> duty = kv*v_s + ka*a_s + ks*sign(v_s)                        feed-forward (motor model)
//             + kp*e + ki*integral(e) + kd*de/dt (filtered)           PID, e = s - yaw
//     -> dead-band: at rest within enter_deg of the goal the PWM is 0 until the error exceeds
//        exit_deg (hysteresis, so potentiometer noise does not make it hunt)
//     -> no push past a yaw limit, |duty| <= max_duty
//
// Anti-windup: the integral only grows while the output is not saturated in the same direction,
// and ki*integral stays within integral_limit_duty.
// Safety: no command for watchdog_ms -> the profile brakes to a stop and holds there (HOLDING);
// an invalid potentiometer reading, or a yaw beyond the limits by more than
// out_of_range_margin_deg,
// -> PWM off and ERROR, latched until the reading is good again and a new command arrives.
// Pure: time comes from the readings and the commands (no clock, no I/O).

#include <cstdint>
#include <optional>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/motor/potentiometer.hpp"
#include "sigtrack/motor/profile.hpp"
#include "sigtrack/motor/types.hpp"

namespace sigtrack::motor {

struct PidGains {
  double kp_duty_per_deg = 0.17;
  double ki_duty_per_deg_s = 1.0;
  double kd_duty_s_per_deg = 0.012;
  double integral_limit_duty = 0.3;  // |ki * integral| never exceeds this
};

// Feed-forward from the motor model (like a "simple motor feed-forward"): the duty that drives the
// profile's velocity against back-EMF, its acceleration against inertia, and static friction.
struct FeedForward {
  double kv_duty_per_deg_s = 0.0;
  double ka_duty_per_deg_s2 = 0.0;
  double ks_duty = 0.0;
};

struct DeadBand {
  double enter_deg = 0.5;  // at rest and this close to the goal: PWM 0
  double exit_deg = 1.0;   // resume control once the error grows beyond this
};

struct ControllerConfig {
  YawLimits limits;
  double out_of_range_margin_deg = 10.0;
  PotentiometerCalibration potentiometer;
  ProfileLimits profile;
  PidGains pid;
  FeedForward feed_forward;
  DeadBand dead_band;
  double max_duty = 1.0;
  double watchdog_ms = 500.0;             // issue 9: no command for 500 ms -> hold
  double min_command_interval_ms = 20.0;  // command rate limit (latest wins in between)
  double velocity_filter_ms = 10.0;       // first-order filter of the measured velocity
  double max_step_ms = 50.0;              // a longer gap between readings is not differentiated
};

enum class CommandResult {
  kApplied,   // the profile now heads for it
  kDeferred,  // too soon after the last one: kept, applied when the interval has passed
};

struct ControllerOutput {
  clock::Nanos time_ns = 0;  // of the reading
  PwmCommand pwm;
  ControlMode mode = ControlMode::kIdle;
  double yaw_deg = 0.0;         // measured (from the potentiometer)
  double velocity_deg_s = 0.0;  // filtered derivative of yaw_deg
  double setpoint_deg = 0.0;    // the profile's position
  double target_deg = 0.0;      // the commanded target after clamping
  double potentiometer_v = 0.0;
  bool in_dead_band = false;
  std::string error;
};

struct ControllerStats {
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_deferred = 0;    // arrived within min_command_interval_ms
  std::uint64_t commands_superseded = 0;  // deferred and replaced by a newer one before applied
  std::uint64_t commands_clamped = 0;     // target outside the yaw limits
  std::uint64_t watchdog_holds = 0;
  std::uint64_t sensor_errors = 0;
};

class PositionController {
 public:
  explicit PositionController(ControllerConfig config);

  // A target yaw (world frame) received at t_ns (same clock as the readings).
  CommandResult command(double target_yaw_deg, clock::Nanos t_ns);
  // One control period: the PWM for this reading.
  const ControllerOutput& step(const MotorReading& reading);
  // PWM off, back to IDLE (until the next command).
  void disable();

  const ControllerOutput& last() const { return out_; }
  const ControllerStats& stats() const { return stats_; }
  const ControllerConfig& config() const { return config_; }
  const TrapezoidalProfile& profile() const { return profile_; }

 private:
  void apply(double target_deg, clock::Nanos t_ns);
  const ControllerOutput& fail(const MotorReading& reading, std::string why);

  ControllerConfig config_;
  TrapezoidalProfile profile_;
  ControllerOutput out_;
  ControllerStats stats_;
  bool initialised_ = false;  // profile and filters started from a reading
  bool has_target_ = false;
  double target_deg_ = 0.0;
  clock::Nanos last_command_ns_ = 0;  // last command received (watchdog)
  std::optional<clock::Nanos> last_applied_ns_;
  std::optional<std::pair<double, clock::Nanos>> pending_;  // deferred command
  clock::Nanos error_since_ns_ = 0;
  bool error_latched_ = false;
  clock::Nanos last_reading_ns_ = 0;
  double last_yaw_deg_ = 0.0;
  double velocity_deg_s_ = 0.0;
  double integral_deg_s_ = 0.0;
  bool in_dead_band_ = false;
  bool has_error_ = false;  // last_error_deg_ holds the previous period's error
  double last_error_deg_ = 0.0;
  double error_rate_deg_s_ = 0.0;  // filtered d(error)/dt
};

}  // namespace sigtrack::motor

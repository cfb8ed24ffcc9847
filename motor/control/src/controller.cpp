#include "sigtrack/motor/controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace sigtrack::motor {

namespace {

double ns_to_s(clock::Nanos ns) { return static_cast<double>(ns) / clock::kNanosPerSecond; }
clock::Nanos ms_to_ns(double ms) { return static_cast<clock::Nanos>(ms * clock::kNanosPerMilli); }
double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

}  // namespace

PositionController::PositionController(ControllerConfig config)
    : config_(config), profile_(config.profile) {}

CommandResult PositionController::command(double target_yaw_deg, clock::Nanos t_ns) {
  last_command_ns_ = std::max(last_command_ns_, t_ns);
  const double clamped = config_.limits.clamp(target_yaw_deg);
  if (clamped != target_yaw_deg) ++stats_.commands_clamped;
  if (last_applied_ns_ && t_ns - *last_applied_ns_ < ms_to_ns(config_.min_command_interval_ms)) {
    if (pending_) ++stats_.commands_superseded;
    pending_ = {clamped, t_ns};
    ++stats_.commands_deferred;
    return CommandResult::kDeferred;
  }
  pending_.reset();
  apply(clamped, t_ns);
  return CommandResult::kApplied;
}

void PositionController::apply(double target_deg, clock::Nanos t_ns) {
  target_deg_ = target_deg;
  has_target_ = true;
  last_applied_ns_ = t_ns;
  ++stats_.commands_applied;
  // The dead band ends by itself if the goal moved (the profile is no longer at its goal); a
  // repeated command for the same target must not end it (attention repeats its command).
  if (initialised_) profile_.set_goal(target_deg);
  if (out_.mode != ControlMode::kError) out_.mode = ControlMode::kTracking;
}

void PositionController::disable() {
  has_target_ = false;
  pending_.reset();
  integral_deg_s_ = 0.0;
  in_dead_band_ = false;
  out_.pwm = PwmCommand::off();
  out_.mode = ControlMode::kIdle;
}

const ControllerOutput& PositionController::fail(const MotorReading& reading, std::string why) {
  if (!error_latched_) ++stats_.sensor_errors;
  error_latched_ = true;
  // A command must arrive after the last bad reading before the motor moves again.
  error_since_ns_ = reading.time_ns;
  initialised_ = false;
  integral_deg_s_ = 0.0;
  in_dead_band_ = false;
  out_.time_ns = reading.time_ns;
  out_.pwm = PwmCommand::off();
  out_.mode = ControlMode::kError;
  out_.potentiometer_v = reading.potentiometer_v;
  out_.velocity_deg_s = 0.0;
  out_.in_dead_band = false;
  out_.error = std::move(why);
  return out_;
}

const ControllerOutput& PositionController::step(const MotorReading& reading) {
  const clock::Nanos t = reading.time_ns;
  const auto& c = config_;
  if (pending_ && last_applied_ns_ &&
      t - *last_applied_ns_ >= ms_to_ns(c.min_command_interval_ms)) {
    const double target = pending_->first;
    pending_.reset();
    apply(target, t);
  }

  // Safety first: a reading we cannot believe turns the PWM off.
  if (!reading.valid)
    return fail(reading, reading.error.empty() ? "no potentiometer reading" : reading.error);
  if (auto bad = c.potentiometer.check(reading.potentiometer_v)) return fail(reading, *bad);
  const double yaw = c.potentiometer.yaw_deg(reading.potentiometer_v);
  if (yaw < c.limits.min_deg - c.out_of_range_margin_deg ||
      yaw > c.limits.max_deg + c.out_of_range_margin_deg)
    return fail(reading,
                fmt::format("potentiometer yaw {:.1f} deg is beyond the limits [{}, {}] "
                            "deg by more than {} deg",
                            yaw, c.limits.min_deg, c.limits.max_deg, c.out_of_range_margin_deg));
  if (error_latched_) {
    if (last_command_ns_ <= error_since_ns_) {
      out_.time_ns = t;
      out_.yaw_deg = yaw;
      out_.potentiometer_v = reading.potentiometer_v;
      out_.setpoint_deg = yaw;
      out_.error = "potentiometer good again; waiting for a new command";
      return out_;  // still kError, PWM off
    }
    error_latched_ = false;
    out_.error.clear();
    out_.mode = has_target_ ? ControlMode::kTracking : ControlMode::kIdle;
  }

  double dt = 0.0;
  if (!initialised_) {
    initialised_ = true;
    has_error_ = false;
    last_yaw_deg_ = yaw;
    velocity_deg_s_ = 0.0;
    integral_deg_s_ = 0.0;
    profile_.reset(yaw);
    if (has_target_) profile_.set_goal(target_deg_);
  } else {
    dt = ns_to_s(t - last_reading_ns_);
    if (dt > c.max_step_ms / 1000.0) dt = c.max_step_ms / 1000.0;  // a stall is not a velocity
    if (dt > 0.0) {
      const double raw_v = (yaw - last_yaw_deg_) / dt;
      const double alpha = dt / (c.velocity_filter_ms / 1000.0 + dt);
      velocity_deg_s_ += alpha * (raw_v - velocity_deg_s_);
    }
  }
  last_reading_ns_ = t;
  last_yaw_deg_ = yaw;

  out_.time_ns = t;
  out_.yaw_deg = yaw;
  out_.velocity_deg_s = velocity_deg_s_;
  out_.potentiometer_v = reading.potentiometer_v;

  if (!has_target_) {
    profile_.reset(yaw);
    out_.mode = ControlMode::kIdle;
    out_.pwm = PwmCommand::off();
    out_.setpoint_deg = yaw;
    out_.target_deg = yaw;
    out_.in_dead_band = false;
    return out_;
  }
  if (out_.mode == ControlMode::kTracking && t - last_command_ns_ > ms_to_ns(c.watchdog_ms)) {
    profile_.stop();  // brake at full deceleration, then hold there
    profile_.set_goal(c.limits.clamp(profile_.goal_deg()));
    out_.mode = ControlMode::kHolding;
    ++stats_.watchdog_holds;
  }
  if (dt > 0.0) profile_.step(dt);

  const double s = profile_.position_deg();
  const double v_s = profile_.velocity_deg_s();
  const double e = s - yaw;
  // The D term uses the error's rate through the same filter as the measured velocity: filtering
  // only the measurement would lag it behind the profile's velocity and brake every turn early.
  if (dt > 0.0 && has_error_) {
    const double alpha = dt / (c.velocity_filter_ms / 1000.0 + dt);
    error_rate_deg_s_ += alpha * ((e - last_error_deg_) / dt - error_rate_deg_s_);
  } else if (!has_error_) {
    error_rate_deg_s_ = 0.0;
  }
  has_error_ = true;
  last_error_deg_ = e;
  if (!profile_.at_goal()) {
    in_dead_band_ = false;
  } else if (in_dead_band_) {
    if (std::fabs(e) > c.dead_band.exit_deg) in_dead_band_ = false;
  } else if (std::fabs(e) < c.dead_band.enter_deg) {
    in_dead_band_ = true;
    integral_deg_s_ = 0.0;  // nothing left to integrate; a stale integral would kick on exit
  }

  double duty = 0.0;
  if (!in_dead_band_) {
    const auto& g = c.pid;
    const auto& f = c.feed_forward;
    const double ff = f.kv_duty_per_deg_s * v_s +
                      f.ka_duty_per_deg_s2 * profile_.acceleration_deg_s2() + f.ks_duty * sign(v_s);
    const double pd = g.kp_duty_per_deg * e + g.kd_duty_s_per_deg * error_rate_deg_s_;
    const double before = ff + pd + g.ki_duty_per_deg_s * integral_deg_s_;
    // Conditional integration: not while saturated in the direction the error pushes.
    const bool saturated = std::fabs(before) >= c.max_duty && sign(before) == sign(e);
    if (!saturated) integral_deg_s_ += e * dt;
    if (g.ki_duty_per_deg_s > 0.0) {
      const double max_i = g.integral_limit_duty / g.ki_duty_per_deg_s;
      integral_deg_s_ = std::clamp(integral_deg_s_, -max_i, max_i);
    }
    duty = std::clamp(ff + pd + g.ki_duty_per_deg_s * integral_deg_s_, -c.max_duty, c.max_duty);
  }
  // Never drive past a limit, whatever the profile or the integral says.
  if ((yaw >= c.limits.max_deg && duty > 0.0) || (yaw <= c.limits.min_deg && duty < 0.0))
    duty = 0.0;

  out_.pwm = PwmCommand{duty, true};
  out_.setpoint_deg = s;
  out_.target_deg = profile_.goal_deg();
  out_.in_dead_band = in_dead_band_;
  out_.error.clear();
  return out_;
}

}  // namespace sigtrack::motor

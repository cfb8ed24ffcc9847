#include "sigtrack/motor/control_config.hpp"

namespace sigtrack::motor {

ControlLoopConfig load_control_config(const config::Section& motor) {
  ControlLoopConfig out;
  auto& c = out.controller;
  {
    const auto s = motor.section("limits");
    c.limits.min_deg = s.required_in_range<double>("min_yaw_deg", -180.0, 180.0);
    c.limits.max_deg = s.required_in_range<double>("max_yaw_deg", -180.0, 180.0);
    if (c.limits.max_deg <= c.limits.min_deg)
      throw s.error("max_yaw_deg", "must be greater than min_yaw_deg");
    c.out_of_range_margin_deg = s.required_in_range<double>("out_of_range_margin_deg", 0.0, 180.0);
  }
  {
    const auto s = motor.section("potentiometer");
    auto& p = c.potentiometer;
    p.volts_at_zero_deg = s.required_in_range<double>("volts_at_zero_deg", -100.0, 100.0);
    p.volts_per_deg = s.required_in_range<double>("volts_per_deg", -10.0, 10.0);
    if (p.volts_per_deg == 0.0) throw s.error("volts_per_deg", "must not be 0");
    p.min_valid_v = s.required_in_range<double>("min_valid_v", -100.0, 100.0);
    p.max_valid_v = s.required_in_range<double>("max_valid_v", -100.0, 100.0);
    if (p.max_valid_v <= p.min_valid_v)
      throw s.error("max_valid_v", "must be greater than min_valid_v");
  }
  {
    const auto s = motor.section("profile");
    c.profile.max_velocity_deg_s = s.required_in_range<double>("max_velocity_deg_s", 0.1, 10000.0);
    c.profile.max_acceleration_deg_s2 =
        s.required_in_range<double>("max_acceleration_deg_s2", 0.1, 1.0e6);
  }
  {
    const auto s = motor.section("pid");
    c.pid.kp_duty_per_deg = s.required_in_range<double>("kp_duty_per_deg", 0.0, 100.0);
    c.pid.ki_duty_per_deg_s = s.required_in_range<double>("ki_duty_per_deg_s", 0.0, 1000.0);
    c.pid.kd_duty_s_per_deg = s.required_in_range<double>("kd_duty_s_per_deg", 0.0, 100.0);
    c.pid.integral_limit_duty = s.required_in_range<double>("integral_limit_duty", 0.0, 1.0);
  }
  {
    const auto s = motor.section("feed_forward");
    c.feed_forward.kv_duty_per_deg_s = s.required_in_range<double>("kv_duty_per_deg_s", 0.0, 1.0);
    c.feed_forward.ka_duty_per_deg_s2 = s.required_in_range<double>("ka_duty_per_deg_s2", 0.0, 1.0);
    c.feed_forward.ks_duty = s.required_in_range<double>("ks_duty", 0.0, 1.0);
  }
  {
    const auto s = motor.section("dead_band");
    c.dead_band.enter_deg = s.required_in_range<double>("enter_deg", 0.0, 45.0);
    c.dead_band.exit_deg = s.required_in_range<double>("exit_deg", 0.0, 45.0);
    if (c.dead_band.exit_deg < c.dead_band.enter_deg)
      throw s.error("exit_deg", "must be at least enter_deg (hysteresis)");
  }
  {
    const auto s = motor.section("control");
    out.period_ms = s.required_in_range<double>("period_ms", 0.1, 1000.0);
    c.velocity_filter_ms = s.required_in_range<double>("velocity_filter_ms", 0.0, 10000.0);
    c.max_step_ms = s.required_in_range<double>("max_step_ms", 0.1, 10000.0);
    out.state_velocity_window_ms =
        s.required_in_range<double>("state_velocity_window_ms", 1.0, 10000.0);
    if (c.max_step_ms < out.period_ms) throw s.error("max_step_ms", "must be at least period_ms");
  }
  c.max_duty = motor.required_in_range<double>("max_duty", 0.0, 1.0);
  c.watchdog_ms = motor.required_in_range<double>("watchdog_ms", 1.0, 3.6e6);
  c.min_command_interval_ms =
      motor.section("command").required_in_range<double>("min_interval_ms", 0.0, 60000.0);
  return out;
}

}  // namespace sigtrack::motor

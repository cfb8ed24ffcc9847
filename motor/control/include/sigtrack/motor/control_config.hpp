#pragma once
// Reads the controller's settings from the `motor` section of config/motor.yaml. Every number is
// required there (the file is where they live and say where they come from); a missing, mistyped
// or out-of-range value is a config::ConfigError naming file, line and key.

#include "sigtrack/config/config.hpp"
#include "sigtrack/motor/controller.hpp"

namespace sigtrack::motor {

struct ControlLoopConfig {
  ControllerConfig controller;
  double period_ms = 5.0;                   // control loop period (reading -> PWM)
  double state_velocity_window_ms = 200.0;  // VelocityEstimator's window (published velocity)
};

// Keys: limits, potentiometer, profile, pid, feed_forward, dead_band, control, max_duty,
// watchdog_ms, command.min_interval_ms.
ControlLoopConfig load_control_config(const config::Section& motor);

}  // namespace sigtrack::motor

#pragma once
// The types the motor parts hand each other: a potentiometer reading, a PWM command, the yaw
// limits and the controller's mode. SIG's body yaw is "a DC motor controlled by a potentiometer"
// (paper 1 §2, paper 2 §2); Motor Control "generates PWM signals to DC motors" (paper 1 §3).
// Angles in degrees in the world frame (DESIGN.md, "Coordinates": positive = to the robot's left).

#include <cmath>
#include <string>

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::motor {

// One sample of the body's potentiometer, through the ADC.
struct MotorReading {
  clock::Nanos time_ns = 0;    // when the ADC was read (local monotonic clock)
  bool valid = false;          // false: no sample, wire broken, ADC error
  double potentiometer_v = 0;  // volts at the ADC input
  std::string error;           // why it is not valid (empty when valid)
};

// What the H-bridge is told: a signed duty (-1..1, positive turns to positive yaw) and whether the
// output stage is enabled at all. Disabled means PWM off, whatever the duty.
struct PwmCommand {
  double duty = 0.0;
  bool enabled = false;

  static PwmCommand off() { return {}; }
};

// The yaw range the controller may drive to; commands outside are clamped into it.
struct YawLimits {
  double min_deg = -90.0;
  double max_deg = 90.0;

  double clamp(double yaw_deg) const { return std::fmin(std::fmax(yaw_deg, min_deg), max_deg); }
  bool contains(double yaw_deg) const { return yaw_deg >= min_deg && yaw_deg <= max_deg; }
};

// The controller's mode; maps one-to-one onto v1::MotorMode.
enum class ControlMode {
  kIdle,      // no command yet: PWM off
  kTracking,  // moving to or holding a commanded target
  kHolding,   // no command for the watchdog time: the profile stopped, holding position
  kError,     // potentiometer lost or out of range: PWM off
  kReplay,    // publishing a recording's body yaw instead of driving anything
};

inline const char* to_string(ControlMode mode) {
  switch (mode) {
    case ControlMode::kIdle:
      return "idle";
    case ControlMode::kTracking:
      return "tracking";
    case ControlMode::kHolding:
      return "holding";
    case ControlMode::kError:
      return "error";
    case ControlMode::kReplay:
      return "replay";
  }
  return "?";
}

}  // namespace sigtrack::motor

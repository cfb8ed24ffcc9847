#pragma once
// The potentiometer on the yaw axis: volts <-> degrees, and which volts are believable. Shared by
// the simulated body (which makes volts from its yaw) and by the controller (which reads them).

#include <cmath>
#include <optional>
#include <string>

namespace sigtrack::motor {

struct PotentiometerCalibration {
  double volts_at_zero_deg = 1.65;  // wiper voltage with the body straight ahead
  double volts_per_deg = 0.011;     // slope (negative if wired the other way round)
  // Outside this band the wiper is off its track or the wire is broken (reads a rail).
  double min_valid_v = 0.05;
  double max_valid_v = 3.25;

  double yaw_deg(double volts) const { return (volts - volts_at_zero_deg) / volts_per_deg; }
  double volts(double yaw_deg) const { return volts_at_zero_deg + yaw_deg * volts_per_deg; }
  // Empty when believable, else why not.
  std::optional<std::string> check(double volts) const {
    if (!std::isfinite(volts)) return std::string("potentiometer reading is not a number");
    if (volts < min_valid_v || volts > max_valid_v)
      return "potentiometer reads " + std::to_string(volts) + " V, outside its valid band [" +
             std::to_string(min_valid_v) + ", " + std::to_string(max_valid_v) +
             "] V (wire broken or wiper off its track)";
    return std::nullopt;
  }
};

}  // namespace sigtrack::motor

#pragma once
// Small helpers shared by the localizer's sources (not part of the public interface).

#include <cmath>
#include <numbers>

namespace sigtrack::audition {

// An angle in radians wrapped to [-pi, pi).
inline double wrap_rad(double x) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return x - kTwoPi * std::floor((x + std::numbers::pi) / kTwoPi);
}

}  // namespace sigtrack::audition

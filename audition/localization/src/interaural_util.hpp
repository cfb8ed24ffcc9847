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

// How well a steering vector explains one bin's 2 x 2 spectral matrix R = [P_L C; C* P_R]:
// a^H R a / (|a|^2 tr R) with a = (10^(IID/40) e^(j IPD/2), 10^(-IID/40) e^(-j IPD/2)), in [0, 1],
// mapped to [-1, 1] like the phase-only cosine (0 = no evidence either way).
inline double steered_power(double power_left, double power_right, double cross_abs,
                            double cross_arg, double ipd_rad, double iid_db) {
  const double trace = power_left + power_right;
  if (!(trace > 0.0)) return 0.0;
  const double rho = std::exp(iid_db * (std::numbers::ln10 / 20.0));  // 10^(IID / 20)
  const double power =
      rho * power_left + power_right / rho + 2.0 * cross_abs * std::cos(cross_arg - ipd_rad);
  return 2.0 * power / ((rho + 1.0 / rho) * trace) - 1.0;
}

}  // namespace sigtrack::audition

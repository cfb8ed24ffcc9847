#include "sigtrack/motor/dc_motor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sigtrack::motor {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}

DcMotorPlant::DcMotorPlant(DcMotorParams params, double yaw_deg)
    : params_(params), theta_rad_(yaw_deg / kDegPerRad) {}

void DcMotorPlant::set_duty(double duty) { duty_ = std::clamp(duty, -1.0, 1.0); }

double DcMotorPlant::yaw_deg() const { return theta_rad_ * kDegPerRad; }
double DcMotorPlant::velocity_deg_s() const { return omega_rad_s_ * kDegPerRad; }

void DcMotorPlant::advance(double dt_s) {
  while (dt_s > 0.0) {
    const double h = std::min(dt_s, params_.step_s);
    substep(h);
    dt_s -= h;
  }
}

void DcMotorPlant::substep(double dt) {
  const auto& p = params_;
  const double n = p.gear_ratio;
  const double voltage = enabled_ ? duty_ * p.supply_v : 0.0;
  // A disabled bridge is open: no current, whatever the back-EMF.
  current_a_ =
      enabled_ ? (voltage - p.back_emf_v_s_per_rad * n * omega_rad_s_) / p.resistance_ohm : 0.0;
  const double tau_motor = p.gear_efficiency * n * p.torque_constant_nm_per_a * current_a_;
  const double inertia = p.load_inertia_kg_m2 + n * n * p.rotor_inertia_kg_m2;
  if (omega_rad_s_ == 0.0 && std::fabs(tau_motor) <= p.coulomb_friction_nm) return;  // stiction
  const double moving_sign =
      omega_rad_s_ != 0.0 ? (omega_rad_s_ > 0 ? 1.0 : -1.0) : (tau_motor > 0 ? 1.0 : -1.0);
  const double tau = tau_motor - p.viscous_friction_nm_s_per_rad * omega_rad_s_ -
                     p.coulomb_friction_nm * moving_sign;
  double omega = omega_rad_s_ + tau / inertia * dt;
  // Friction stops the body; it does not reverse it.
  if (omega * moving_sign < 0.0 && std::fabs(tau_motor) <= p.coulomb_friction_nm) omega = 0.0;
  omega_rad_s_ = omega;
  theta_rad_ += omega_rad_s_ * dt;
  const double lo = p.min_stop_deg / kDegPerRad;
  const double hi = p.max_stop_deg / kDegPerRad;
  if (theta_rad_ < lo || theta_rad_ > hi) {
    theta_rad_ = std::clamp(theta_rad_, lo, hi);
    omega_rad_s_ = 0.0;
  }
}

SimulatedPotentiometer::SimulatedPotentiometer(PotentiometerCalibration calibration, AdcParams adc,
                                               std::uint64_t seed)
    : calibration_(calibration), adc_(adc), rng_(seed), noise_(0.0, adc.noise_v) {}

double SimulatedPotentiometer::scale_mv_per_count() const {
  return adc_.vref_v * 1000.0 / static_cast<double>((1 << adc_.bits) - 1);
}

int SimulatedPotentiometer::raw(double yaw_deg) {
  if (disconnected_) return 0;
  const double volts = calibration_.volts(yaw_deg) + (adc_.noise_v > 0.0 ? noise_(rng_) : 0.0);
  const int max_count = (1 << adc_.bits) - 1;
  const double counts = std::round(volts * 1000.0 / scale_mv_per_count());
  return static_cast<int>(std::clamp(counts, 0.0, static_cast<double>(max_count)));
}

}  // namespace sigtrack::motor

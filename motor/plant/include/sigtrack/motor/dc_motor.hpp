#pragma once
// The simulated body yaw axis: a permanent-magnet DC motor behind a gearbox turning SIG's body,
// driven by an H-bridge whose averaged output is duty * supply voltage, and read by a potentiometer
// through an ADC (issue 9, "sim"). The parameters in config/motor.yaml are those of a real small
// gear motor (Pololu 37D 50:1 12 V; the derivations are there).
//
// Model (output shaft, SI units), integrated with semi-implicit Euler in small sub-steps:
//   i      = (V - Ke * N * w) / R                  armature current; inductance neglected: its
//                                                  L/R (~1 ms for this size) is far below the
//                                                  mechanical time constant and the control period
//   tau_m  = eta * N * Kt * i                      motor torque at the output (gearbox efficiency)
//   J      = J_load + N^2 * J_rotor                rotor inertia reflected through the gear
//   J dw/dt = tau_m - b * w - tau_c * sign(w)      viscous and Coulomb friction; stiction: at rest
//                                                  it stays at rest while |tau_m| <= tau_c
// End stops (hard, inelastic) at the mechanical range. Pure: no clock, time is given.

#include <cstdint>
#include <random>

#include "sigtrack/motor/potentiometer.hpp"

namespace sigtrack::motor {

struct DcMotorParams {
  double supply_v = 12.0;
  double resistance_ohm = 2.18;
  double torque_constant_nm_per_a = 0.01104;
  double back_emf_v_s_per_rad = 0.01104;
  double rotor_inertia_kg_m2 = 5.0e-6;
  double gear_ratio = 50.0;
  double gear_efficiency = 0.68;
  double load_inertia_kg_m2 = 0.05;
  double coulomb_friction_nm = 0.175;
  double viscous_friction_nm_s_per_rad = 0.01;
  double min_stop_deg = -120.0;
  double max_stop_deg = 120.0;
  double step_s = 2.0e-4;  // integration sub-step
};

class DcMotorPlant {
 public:
  explicit DcMotorPlant(DcMotorParams params, double yaw_deg = 0.0);

  // Signed duty, clamped to -1..1; the H-bridge output is duty * supply_v.
  void set_duty(double duty);
  // Output disabled: the bridge is off, no current flows (the motor coasts).
  void set_enabled(bool enabled) { enabled_ = enabled; }
  void advance(double dt_s);

  double yaw_deg() const;
  double velocity_deg_s() const;
  double current_a() const { return current_a_; }
  double duty() const { return duty_; }
  const DcMotorParams& params() const { return params_; }

 private:
  void substep(double dt);

  DcMotorParams params_;
  double theta_rad_ = 0.0;
  double omega_rad_s_ = 0.0;
  double duty_ = 0.0;
  double current_a_ = 0.0;
  bool enabled_ = true;
};

struct AdcParams {
  int bits = 12;
  double vref_v = 3.3;
  double noise_v = 0.001;  // rms, at the wiper (contact noise and pickup)
};

// The potentiometer through the ADC, as an IIO driver reports it: in_voltageX_raw and
// in_voltage_scale (millivolts per count).
class SimulatedPotentiometer {
 public:
  SimulatedPotentiometer(PotentiometerCalibration calibration, AdcParams adc, std::uint64_t seed);

  // The ADC count for the body at yaw_deg (noise added, then quantised and clamped).
  int raw(double yaw_deg);
  double scale_mv_per_count() const;
  // Simulated fault: the wiper wire broken; the ADC then reads 0 counts.
  void set_disconnected(bool disconnected) { disconnected_ = disconnected; }
  bool disconnected() const { return disconnected_; }

 private:
  PotentiometerCalibration calibration_;
  AdcParams adc_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  bool disconnected_ = false;
};

}  // namespace sigtrack::motor

// The DC gear motor model against its datasheet (Pololu 37D 50:1 12 V: 200 RPM at 0.2 A no load,
// 5.5 A stall) and hand-computed dynamics; the potentiometer's ADC.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sigtrack/motor/dc_motor.hpp"

namespace sigtrack::motor {
namespace {

// The parameters config/motor.yaml derives from the datasheet (the struct defaults are the same).
DcMotorParams pololu_37d_50() { return DcMotorParams{}; }

TEST(DcMotorPlant, NoLoadSpeedAtFullDutyIsTheDatasheets200Rpm) {
  auto p = pololu_37d_50();
  // No load: only the gearbox's own friction, which the datasheet's 0.2 A no-load current is:
  // tau_c = 0.2 A * Kt * N * eta.
  p.coulomb_friction_nm = 0.2 * p.torque_constant_nm_per_a * p.gear_ratio * p.gear_efficiency;
  p.viscous_friction_nm_s_per_rad = 0.0;
  p.min_stop_deg = -1e6;
  p.max_stop_deg = 1e6;
  DcMotorPlant m(p);
  m.set_enabled(true);
  m.set_duty(1.0);
  m.advance(5.0);  // > 7 mechanical time constants (0.66 s)
  const double rpm = m.velocity_deg_s() / 6.0;
  // Datasheet: 200 RPM; the model was derived from it, so only rounding of R (2.18) and Ke remain.
  EXPECT_NEAR(rpm, 200.0, 1.0);
  EXPECT_NEAR(m.current_a(), 0.2, 0.01);
}

TEST(DcMotorPlant, StalledAtFullDutyDrawsTheStallCurrent) {
  auto p = pololu_37d_50();
  DcMotorPlant m(p, p.max_stop_deg);  // against the end stop
  m.set_enabled(true);
  m.set_duty(1.0);
  m.advance(0.1);
  EXPECT_DOUBLE_EQ(m.velocity_deg_s(), 0.0);
  EXPECT_DOUBLE_EQ(m.yaw_deg(), p.max_stop_deg);
  EXPECT_NEAR(m.current_a(), 5.5, 0.01);  // datasheet stall current at 12 V
  // Stall torque at the output: eta N Kt I = 2.06 N m = 210 kg mm (datasheet).
  const double torque_kg_mm = p.gear_efficiency * p.gear_ratio * p.torque_constant_nm_per_a *
                              m.current_a() / 9.80665 * 1000.0;
  EXPECT_NEAR(torque_kg_mm, 210.0, 3.0);
}

TEST(DcMotorPlant, TheSpeedRisesWithTheMechanicalTimeConstant) {
  auto p = pololu_37d_50();
  p.coulomb_friction_nm = 0.0;
  p.viscous_friction_nm_s_per_rad = 0.0;
  p.min_stop_deg = -1e6;
  p.max_stop_deg = 1e6;
  const double n = p.gear_ratio;
  const double inertia = p.load_inertia_kg_m2 + n * n * p.rotor_inertia_kg_m2;
  const double damping = p.gear_efficiency * n * n * p.torque_constant_nm_per_a *
                         p.back_emf_v_s_per_rad / p.resistance_ohm;
  const double tau_s = inertia / damping;  // 0.0625 / 0.0950 = 0.658 s
  const double final_deg_s = p.supply_v / (p.back_emf_v_s_per_rad * n) * 180.0 / std::numbers::pi;
  DcMotorPlant m(p);
  m.set_enabled(true);
  m.set_duty(1.0);
  m.advance(tau_s);
  // First-order step: 1 - 1/e of the final speed after one time constant (Euler with 0.2 ms
  // sub-steps against a 0.66 s time constant: error well under 0.1 %).
  EXPECT_NEAR(m.velocity_deg_s() / final_deg_s, 1.0 - std::exp(-1.0), 1e-3);
}

TEST(DcMotorPlant, StictionHoldsTheBodyAgainstASmallDuty) {
  auto p = pololu_37d_50();
  DcMotorPlant m(p, 10.0);
  m.set_enabled(true);
  // 5 % duty: 0.6 V -> 0.275 A -> 0.10 N m at the output, below the 0.175 N m of Coulomb friction.
  m.set_duty(0.05);
  m.advance(1.0);
  EXPECT_DOUBLE_EQ(m.yaw_deg(), 10.0);
  // 20 % duty: 0.41 N m at rest, more than the friction: it moves.
  m.set_duty(0.2);
  m.advance(0.2);
  EXPECT_GT(m.yaw_deg(), 10.0);
  // Disabled: no current, it coasts to a stop (friction) and stays.
  m.set_enabled(false);
  m.advance(2.0);
  EXPECT_EQ(m.current_a(), 0.0);
  EXPECT_DOUBLE_EQ(m.velocity_deg_s(), 0.0);
}

TEST(SimulatedPotentiometer, CountsFollowTheCalibrationAndSaturateAtTheRails) {
  PotentiometerCalibration cal;  // 1.65 V at 0 deg, 0.011 V/deg
  SimulatedPotentiometer pot(cal, AdcParams{12, 3.3, 0.0}, 1);
  const double lsb_v = 3.3 / 4095.0;
  EXPECT_NEAR(pot.scale_mv_per_count(), lsb_v * 1000.0, 1e-12);
  EXPECT_EQ(pot.raw(0.0), 2048);  // 1.65 V / 0.806 mV = 2047.5, rounded away from zero
  // 13.65 counts a degree: 10.5 deg = 2047.5 + 143.3 = 2190.8 counts (away from a rounding tie).
  EXPECT_EQ(pot.raw(10.5), 2191);
  EXPECT_EQ(pot.raw(200.0), 4095);  // 3.85 V: saturated
  EXPECT_EQ(pot.raw(-200.0), 0);
  pot.set_disconnected(true);
  EXPECT_EQ(pot.raw(0.0), 0);
}

TEST(SimulatedPotentiometer, NoiseHasTheConfiguredRms) {
  PotentiometerCalibration cal;
  SimulatedPotentiometer pot(cal, AdcParams{12, 3.3, 0.001}, 7);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = pot.raw(0.0) * pot.scale_mv_per_count() / 1000.0 - 1.65;
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n;
  const double rms = std::sqrt(sum2 / n - mean * mean);
  // 1 mV of noise plus the quantisation's LSB/sqrt(12) = 0.23 mV: sqrt(1 + 0.054) = 1.027 mV;
  // 20000 samples estimate an rms to ~0.5 %, so 3 % is generous.
  EXPECT_NEAR(rms, 1.027e-3, 0.03e-3);
  EXPECT_NEAR(mean, 0.0, 0.1e-3);  // 2048 counts is 1.6504 V: 0.4 mV of rounding bias at most
}

}  // namespace
}  // namespace sigtrack::motor

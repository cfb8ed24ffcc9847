#include "sigtrack/motor/plant_config.hpp"

namespace sigtrack::motor {

SimPlantConfig load_sim_plant_config(const config::Section& sim) {
  SimPlantConfig c;
  c.seed = sim.required<std::uint64_t>("seed");
  c.initial_yaw_deg = sim.required_in_range<double>("initial_yaw_deg", -180.0, 180.0);
  auto& m = c.motor;
  m.step_s = sim.required_in_range<double>("step_us", 1.0, 10000.0) * 1e-6;
  m.supply_v = sim.required_in_range<double>("supply_v", 0.1, 1000.0);
  {
    const auto s = sim.section("motor");
    m.resistance_ohm = s.required_in_range<double>("resistance_ohm", 1e-3, 1e4);
    m.torque_constant_nm_per_a =
        s.required_in_range<double>("torque_constant_nm_per_a", 1e-6, 100.0);
    m.back_emf_v_s_per_rad = s.required_in_range<double>("back_emf_v_s_per_rad", 1e-6, 100.0);
    m.rotor_inertia_kg_m2 = s.required_in_range<double>("rotor_inertia_kg_m2", 0.0, 10.0);
  }
  {
    const auto s = sim.section("gear");
    m.gear_ratio = s.required_in_range<double>("ratio", 1.0, 1e5);
    m.gear_efficiency = s.required_in_range<double>("efficiency", 0.01, 1.0);
  }
  {
    const auto s = sim.section("load");
    m.load_inertia_kg_m2 = s.required_in_range<double>("inertia_kg_m2", 1e-9, 1e4);
    m.coulomb_friction_nm = s.required_in_range<double>("coulomb_friction_nm", 0.0, 1e4);
    m.viscous_friction_nm_s_per_rad =
        s.required_in_range<double>("viscous_friction_nm_s_per_rad", 0.0, 1e4);
  }
  {
    const auto s = sim.section("end_stops");
    m.min_stop_deg = s.required_in_range<double>("min_deg", -360.0, 360.0);
    m.max_stop_deg = s.required_in_range<double>("max_deg", -360.0, 360.0);
    if (m.max_stop_deg <= m.min_stop_deg) throw s.error("max_deg", "must be greater than min_deg");
    if (c.initial_yaw_deg < m.min_stop_deg || c.initial_yaw_deg > m.max_stop_deg)
      throw sim.error("initial_yaw_deg", "must lie between the end stops");
  }
  {
    const auto s = sim.section("adc");
    c.adc.bits = s.required_in_range<int>("bits", 4, 24);
    c.adc.vref_v = s.required_in_range<double>("vref_v", 0.01, 100.0);
    c.adc.noise_v = s.required_in_range<double>("noise_v", 0.0, 10.0);
  }
  return c;
}

}  // namespace sigtrack::motor

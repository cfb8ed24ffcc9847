#pragma once
// Reads the simulated body (`motor.sim` in config/motor.yaml): every number required, errors name
// file, line and key.

#include <cstdint>

#include "sigtrack/config/config.hpp"
#include "sigtrack/motor/dc_motor.hpp"

namespace sigtrack::motor {

struct SimPlantConfig {
  DcMotorParams motor;
  AdcParams adc;
  double initial_yaw_deg = 0.0;
  std::uint64_t seed = 1;
};

// Keys: seed, initial_yaw_deg, step_us, supply_v, motor{...}, gear{...}, load{...},
// end_stops_deg, adc{...}.
SimPlantConfig load_sim_plant_config(const config::Section& sim);

}  // namespace sigtrack::motor

#include "sigtrack/motor/sim_backend.hpp"

#include <fmt/format.h>

namespace sigtrack::motor {

SimBackend::SimBackend(const SimPlantConfig& config, const PotentiometerCalibration& calibration,
                       clock::Nanos start_ns)
    : plant_(config.motor, config.initial_yaw_deg),
      pot_(calibration, config.adc, config.seed),
      now_ns_(start_ns) {
  plant_.set_enabled(false);
}

std::string SimBackend::describe() const {
  const auto& p = plant_.params();
  return fmt::format("simulated DC gear motor ({} V, {}:1, load {} kg m^2)", p.supply_v,
                     p.gear_ratio, p.load_inertia_kg_m2);
}

MotorReading SimBackend::read(clock::Nanos now_ns) {
  if (now_ns > now_ns_) {
    plant_.advance(static_cast<double>(now_ns - now_ns_) / clock::kNanosPerSecond);
    now_ns_ = now_ns;
  }
  MotorReading r;
  r.time_ns = now_ns;
  r.potentiometer_v = pot_.raw(plant_.yaw_deg()) * pot_.scale_mv_per_count() / 1000.0;
  r.valid = true;
  return r;
}

void SimBackend::write(const PwmCommand& pwm) {
  plant_.set_enabled(pwm.enabled);
  plant_.set_duty(pwm.enabled ? pwm.duty : 0.0);
}

void SimBackend::shutdown() noexcept {
  plant_.set_duty(0.0);
  plant_.set_enabled(false);
}

}  // namespace sigtrack::motor

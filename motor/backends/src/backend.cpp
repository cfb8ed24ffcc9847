#include "sigtrack/motor/backend.hpp"

#include <stdexcept>

#include "sigtrack/motor/replay_backend.hpp"
#include "sigtrack/motor/sim_backend.hpp"
#include "sigtrack/motor/sysfs_backend.hpp"

namespace sigtrack::motor {

std::unique_ptr<MotorBackend> open_motor_backend(const BackendConfig& config,
                                                 const PotentiometerCalibration& calibration,
                                                 clock::Nanos start_ns) {
  if (config.backend == "sim")
    return std::make_unique<SimBackend>(config.sim, calibration, start_ns);
  if (config.backend == "sysfs") return std::make_unique<SysfsBackend>(config.sysfs);
  if (config.backend == "replay") return std::make_unique<ReplayBackend>(config.replay, start_ns);
  throw std::invalid_argument("unknown motor backend '" + config.backend +
                              "' (expected sim, sysfs or replay)");
}

}  // namespace sigtrack::motor

#pragma once
// The backends' settings (config/motor.yaml: motor.backend, motor.sim, motor.sysfs, motor.replay).
// Every section is read (and checked) whichever backend is chosen, so a typo never hides.

#include <cstdint>
#include <filesystem>
#include <string>

#include "sigtrack/config/config.hpp"
#include "sigtrack/motor/plant_config.hpp"
#include "sigtrack/motor/potentiometer.hpp"

namespace sigtrack::motor {

struct GpioConfig {
  std::string backend = "sysfs";  // sysfs | gpiod
  std::filesystem::path sysfs_root = "/sys/class/gpio";
  std::filesystem::path chip = "/dev/gpiochip0";  // gpiod
  int line = 0;
  bool active_low = false;
};

struct SysfsConfig {
  std::filesystem::path pwm_chip = "/sys/class/pwm/pwmchip0";
  int pwm_channel = 0;
  std::int64_t pwm_period_ns = 50'000;
  bool invert_direction = false;
  GpioConfig direction;
  std::filesystem::path adc_device = "/sys/bus/iio/devices/iio:device0";
  int adc_channel = 0;
  int export_timeout_ms = 1000;
};

struct ReplayConfig {
  std::filesystem::path log;  // .siglog or .jsonl of MotorState
  std::string node;           // only states of this node ("" = any)
};

struct BackendConfig {
  std::string backend = "sim";
  SimPlantConfig sim;
  SysfsConfig sysfs;
  ReplayConfig replay;
};

BackendConfig load_backend_config(const config::Section& motor);

}  // namespace sigtrack::motor

#pragma once
// The H-bridge's direction input: one GPIO line behind an interface, so the PWM backend does not
// care whether it is driven through the legacy sysfs GPIO files (/sys/class/gpio/gpioN/{direction,
// value}) or libgpiod on /dev/gpiochipN (built only where libgpiod is found at build time; this
// machine's kernel has no GPIO character devices, so only its error path is tested here).

#include <memory>
#include <string>

#include "sigtrack/motor/backend_config.hpp"

namespace sigtrack::motor {

class DirectionLine {
 public:
  virtual ~DirectionLine() = default;
  // Drives the line: true = the "positive yaw" level (after active_low).
  virtual void set(bool positive) = 0;
  virtual std::string describe() const = 0;
};

// The sysfs GPIO line: exports it if needed, sets it as an output driven low.
std::unique_ptr<DirectionLine> open_sysfs_gpio(const GpioConfig& config, int export_timeout_ms);
// The libgpiod line (config.chip, config.line): requested as an output, inactive, consumer
// "sig-motor". Throws std::runtime_error naming the chip if it cannot be opened or requested, or
// if this build has no libgpiod.
std::unique_ptr<DirectionLine> open_gpiod_line(const GpioConfig& config);
// True if this build has the libgpiod line.
bool gpiod_available();
// Chooses by config.backend ("sysfs" or "gpiod").
std::unique_ptr<DirectionLine> open_direction_line(const GpioConfig& config, int export_timeout_ms);

}  // namespace sigtrack::motor

// Built when libgpiod was not found: the gpiod direction line says so instead of existing.
#include <stdexcept>

#include "sigtrack/motor/direction_gpio.hpp"

namespace sigtrack::motor {

bool gpiod_available() { return false; }

std::unique_ptr<DirectionLine> open_gpiod_line(const GpioConfig&) {
  throw std::runtime_error(
      "motor.sysfs.direction_gpio.backend 'gpiod' is not built into this sig-motor (libgpiod was "
      "not found at build time: install libgpiod-dev and rebuild); use 'sysfs'");
}

}  // namespace sigtrack::motor

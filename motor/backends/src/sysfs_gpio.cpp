// The direction GPIO through the legacy sysfs interface (Documentation/admin-guide/gpio/sysfs.rst):
// write N to export, "low" to gpioN/direction (output, initially low, glitch-free), then 0/1 to
// gpioN/value.
#include <fmt/format.h>

#include "sigtrack/motor/direction_gpio.hpp"
#include "sysfs_io.hpp"

namespace sigtrack::motor {

namespace {

class SysfsGpioLine final : public DirectionLine {
 public:
  SysfsGpioLine(const GpioConfig& c, int export_timeout_ms)
      : dir_(c.sysfs_root / fmt::format("gpio{}", c.line)), active_low_(c.active_low) {
    sysfs::export_if_needed(c.sysfs_root / "export", dir_, c.line, export_timeout_ms);
    // "low"/"high" set the direction and the initial level in one step; the idle level is the
    // inactive one.
    sysfs::write_attribute(dir_ / "direction", active_low_ ? "high" : "low");
  }
  void set(bool positive) override {
    if (known_ && positive == last_) return;
    sysfs::write_attribute(dir_ / "value", (positive != active_low_) ? "1" : "0");
    last_ = positive;
    known_ = true;
  }
  std::string describe() const override {
    return fmt::format("sysfs GPIO {}{}", dir_.string(), active_low_ ? " (active low)" : "");
  }

 private:
  std::filesystem::path dir_;
  bool active_low_;
  bool known_ = false;
  bool last_ = false;
};

}  // namespace

std::unique_ptr<DirectionLine> open_sysfs_gpio(const GpioConfig& config, int export_timeout_ms) {
  return std::make_unique<SysfsGpioLine>(config, export_timeout_ms);
}

std::unique_ptr<DirectionLine> open_direction_line(const GpioConfig& config,
                                                   int export_timeout_ms) {
  if (config.backend == "sysfs") return open_sysfs_gpio(config, export_timeout_ms);
  if (config.backend == "gpiod") return open_gpiod_line(config);
  throw std::invalid_argument("unknown direction GPIO backend '" + config.backend +
                              "' (expected sysfs or gpiod)");
}

}  // namespace sigtrack::motor

#include "sigtrack/motor/sysfs_backend.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sysfs_io.hpp"

namespace sigtrack::motor {

SysfsBackend::SysfsBackend(const SysfsConfig& config, std::unique_ptr<DirectionLine> direction)
    : config_(config),
      pwm_dir_(config.pwm_chip / fmt::format("pwm{}", config.pwm_channel)),
      direction_(std::move(direction)) {
  // The PWM goes off first: if the GPIO or the ADC then fails to open, a PWM left running by a
  // crashed run is stopped all the same.
  sysfs::export_if_needed(config.pwm_chip / "export", pwm_dir_, config.pwm_channel,
                          config.export_timeout_ms);
  write_enable(false);
  write_duty_ns(0);
  sysfs::write_attribute(pwm_dir_ / "period", std::to_string(config.pwm_period_ns));
  if (!direction_) direction_ = open_direction_line(config.direction, config.export_timeout_ms);
  adc_ = std::make_unique<IioAdc>(config.adc_device, config.adc_channel);
  direction_->set(!config.invert_direction);
  direction_positive_ = 1;
}

SysfsBackend::~SysfsBackend() { shutdown(); }

std::string SysfsBackend::describe() const {
  return fmt::format("sysfs PWM {} ({} ns period), direction {}, {}", pwm_dir_.string(),
                     config_.pwm_period_ns, direction_->describe(), adc_->describe());
}

MotorReading SysfsBackend::read(clock::Nanos now_ns) { return adc_->read(now_ns); }

void SysfsBackend::write_duty_ns(std::int64_t ns) {
  if (ns == duty_ns_) return;
  sysfs::write_attribute(pwm_dir_ / "duty_cycle", std::to_string(ns));
  duty_ns_ = ns;
}

void SysfsBackend::write_enable(bool on) {
  if (enabled_ == static_cast<int>(on)) return;
  sysfs::write_attribute(pwm_dir_ / "enable", on ? "1" : "0");
  enabled_ = on ? 1 : 0;
}

void SysfsBackend::write(const PwmCommand& pwm) {
  if (!pwm.enabled || !std::isfinite(pwm.duty)) {
    write_duty_ns(0);
    write_enable(false);
    return;
  }
  const double magnitude = std::fmin(std::fabs(pwm.duty), 1.0);
  const auto ns = static_cast<std::int64_t>(
      std::llround(magnitude * static_cast<double>(config_.pwm_period_ns)));
  const int positive = pwm.duty >= 0.0 ? 1 : 0;
  if (ns > 0 && positive != direction_positive_) {
    write_duty_ns(0);  // never the old duty in the new direction
    direction_->set((positive == 1) != config_.invert_direction);
    direction_positive_ = positive;
  }
  write_duty_ns(ns);
  write_enable(true);
}

void SysfsBackend::shutdown() noexcept {
  // Each step on its own: a failing duty write must not keep enable from going to 0.
  try {
    sysfs::write_attribute(pwm_dir_ / "duty_cycle", "0");
    duty_ns_ = 0;
  } catch (...) {
  }
  try {
    sysfs::write_attribute(pwm_dir_ / "enable", "0");
    enabled_ = 0;
  } catch (...) {
  }
}

}  // namespace sigtrack::motor

#pragma once
// Linux PWM through sysfs (Documentation/driver-api/pwm.rst, "Using PWMs with the sysfs
// interface"): pwmchipN/export, then pwmchipN/pwmM/{period,duty_cycle,enable} in nanoseconds; the
// sign of the duty on a direction GPIO (a sign-magnitude H-bridge such as a DRV8871 in PWM/DIR
// wiring, or an L298N with an inverter); the potentiometer through an IIO ADC.
//
// Order of writes: at open, enable 0, duty_cycle 0, period, (duty_cycle must never exceed
// period); on a direction change the duty goes to 0 before the GPIO flips, so the bridge never
// sees the old duty in the new direction; shutdown writes duty_cycle 0 and enable 0.

#include <memory>

#include "sigtrack/motor/backend.hpp"
#include "sigtrack/motor/direction_gpio.hpp"
#include "sigtrack/motor/iio_adc.hpp"

namespace sigtrack::motor {

class SysfsBackend final : public MotorBackend {
 public:
  // Throws std::runtime_error naming the file on any I/O error at open. `direction`: a direction
  // line of the caller's (tests, other GPIO drivers); nullptr opens config.direction.
  explicit SysfsBackend(const SysfsConfig& config,
                        std::unique_ptr<DirectionLine> direction = nullptr);
  ~SysfsBackend() override;

  std::string describe() const override;
  MotorReading read(clock::Nanos now_ns) override;
  // Throws std::runtime_error naming the file if the write fails.
  void write(const PwmCommand& pwm) override;
  void shutdown() noexcept override;

 private:
  void write_duty_ns(std::int64_t ns);
  void write_enable(bool on);

  SysfsConfig config_;
  std::filesystem::path pwm_dir_;
  std::unique_ptr<DirectionLine> direction_;
  std::unique_ptr<IioAdc> adc_;
  std::int64_t duty_ns_ = -1;  // last written, -1 = unknown
  int enabled_ = -1;
  int direction_positive_ = -1;
};

}  // namespace sigtrack::motor

#pragma once
// The potentiometer through an IIO ADC (Documentation/ABI/testing/sysfs-bus-iio):
// volts = (in_voltageX_raw + in_voltageX_offset) * scale / 1000, scale in millivolts per count from
// in_voltageX_scale or the shared in_voltage_scale; the offset file is optional.

#include <filesystem>
#include <string>

#include "sigtrack/motor/types.hpp"

namespace sigtrack::motor {

class IioAdc {
 public:
  // Throws std::runtime_error naming the file if the scale cannot be read.
  IioAdc(std::filesystem::path device, int channel);
  // A failed or garbled read is an invalid reading with the reason, not an exception: a lost
  // sensor is a state the controller handles (PWM off), not a crash.
  MotorReading read(clock::Nanos now_ns) const;
  double scale_mv_per_count() const { return scale_mv_; }
  std::string describe() const;

 private:
  std::filesystem::path raw_path_;
  double scale_mv_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace sigtrack::motor

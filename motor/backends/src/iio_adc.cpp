#include "sigtrack/motor/iio_adc.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "sysfs_io.hpp"

namespace sigtrack::motor {

namespace {

bool parse_double(const std::string& text, double& out) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

}  // namespace

IioAdc::IioAdc(std::filesystem::path device, int channel)
    : raw_path_(device / fmt::format("in_voltage{}_raw", channel)) {
  const auto own_scale = device / fmt::format("in_voltage{}_scale", channel);
  const auto scale_path =
      std::filesystem::exists(own_scale) ? own_scale : device / "in_voltage_scale";
  std::string text, error;
  if (!sysfs::read_attribute(scale_path, text, error))
    throw std::runtime_error("IIO ADC scale: " + error);
  if (!parse_double(text, scale_mv_) || !(scale_mv_ > 0.0))
    throw std::runtime_error(
        fmt::format("{}: expected a positive number (millivolts per count), "
                    "read '{}'",
                    scale_path.string(), text));
  const auto offset_path = device / fmt::format("in_voltage{}_offset", channel);
  if (std::filesystem::exists(offset_path)) {
    if (!sysfs::read_attribute(offset_path, text, error) || !parse_double(text, offset_))
      throw std::runtime_error("IIO ADC offset: cannot read a number from " + offset_path.string());
  }
}

MotorReading IioAdc::read(clock::Nanos now_ns) const {
  MotorReading r;
  r.time_ns = now_ns;
  std::string text;
  if (!sysfs::read_attribute(raw_path_, text, r.error)) return r;
  double raw = 0.0;
  if (!parse_double(text, raw)) {
    r.error = fmt::format("{}: expected an ADC count, read '{}'", raw_path_.string(), text);
    return r;
  }
  r.potentiometer_v = (raw + offset_) * scale_mv_ / 1000.0;
  r.valid = true;
  return r;
}

std::string IioAdc::describe() const {
  return fmt::format("IIO ADC {} ({} mV/count)", raw_path_.string(), scale_mv_);
}

}  // namespace sigtrack::motor

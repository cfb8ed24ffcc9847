// The direction GPIO through libgpiod 1.x (Debian 12's libgpiod-dev 1.6): the character device
// /dev/gpiochipN, a line requested as an output by consumer "sig-motor". Active-low is the
// request's flag, so set(true) always means "positive yaw".
#include <fmt/format.h>
#include <gpiod.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "sigtrack/motor/direction_gpio.hpp"

namespace sigtrack::motor {

namespace {

class GpiodLine final : public DirectionLine {
 public:
  explicit GpiodLine(const GpioConfig& c) : chip_path_(c.chip.string()), offset_(c.line) {
    chip_ = gpiod_chip_open(chip_path_.c_str());
    if (chip_ == nullptr)
      throw std::runtime_error(
          fmt::format("cannot open GPIO chip {}: {}", chip_path_, std::strerror(errno)));
    line_ = gpiod_chip_get_line(chip_, static_cast<unsigned>(offset_));
    if (line_ == nullptr) {
      const int err = errno;
      gpiod_chip_close(chip_);
      throw std::runtime_error(
          fmt::format("GPIO chip {} has no line {}: {}", chip_path_, offset_, std::strerror(err)));
    }
    const int flags = c.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    if (gpiod_line_request_output_flags(line_, "sig-motor", flags, 0) < 0) {
      const int err = errno;
      gpiod_chip_close(chip_);
      throw std::runtime_error(fmt::format("cannot request line {} of {} as an output: {}", offset_,
                                           chip_path_, std::strerror(err)));
    }
  }
  ~GpiodLine() override {
    gpiod_line_release(line_);
    gpiod_chip_close(chip_);
  }
  GpiodLine(const GpiodLine&) = delete;
  GpiodLine& operator=(const GpiodLine&) = delete;

  void set(bool positive) override {
    if (gpiod_line_set_value(line_, positive ? 1 : 0) < 0)
      throw std::runtime_error(
          fmt::format("cannot set line {} of {}: {}", offset_, chip_path_, std::strerror(errno)));
  }
  std::string describe() const override {
    return fmt::format("libgpiod line {} of {}", offset_, chip_path_);
  }

 private:
  std::string chip_path_;
  int offset_;
  gpiod_chip* chip_ = nullptr;
  gpiod_line* line_ = nullptr;
};

}  // namespace

bool gpiod_available() { return true; }

std::unique_ptr<DirectionLine> open_gpiod_line(const GpioConfig& config) {
  return std::make_unique<GpiodLine>(config);
}

}  // namespace sigtrack::motor

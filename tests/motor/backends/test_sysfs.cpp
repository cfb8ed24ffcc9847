// The sysfs backend's file protocol against a temporary directory laid out like
// /sys/class/pwm/pwmchip0/pwm0, /sys/class/gpio/gpio17 and an IIO device.
#include <gtest/gtest.h>

#include <fstream>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/motor/sysfs_backend.hpp"

namespace sigtrack::motor {
namespace {

using sigtrack::testing::read_file;
using sigtrack::testing::TempDir;

std::string attr(const std::filesystem::path& p) {
  auto s = read_file(p);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

struct FakeSys {
  TempDir dir{"motor-sysfs"};
  std::filesystem::path chip = dir / "class/pwm/pwmchip0";
  std::filesystem::path pwm = chip / "pwm0";
  std::filesystem::path gpio_root = dir / "class/gpio";
  std::filesystem::path gpio = gpio_root / "gpio17";
  std::filesystem::path iio = dir / "bus/iio/devices/iio:device0";

  FakeSys() {
    // What the kernel shows after export: the files exist, PWM off.
    dir.write("class/pwm/pwmchip0/export", "");
    dir.write("class/pwm/pwmchip0/pwm0/period", "0\n");
    dir.write("class/pwm/pwmchip0/pwm0/duty_cycle", "0\n");
    dir.write("class/pwm/pwmchip0/pwm0/enable", "1\n");  // left on by a crashed run
    dir.write("class/gpio/export", "");
    dir.write("class/gpio/gpio17/direction", "in\n");
    dir.write("class/gpio/gpio17/value", "0\n");
    dir.write("bus/iio/devices/iio:device0/in_voltage0_raw", "2048\n");
    dir.write("bus/iio/devices/iio:device0/in_voltage_scale", "0.805860805\n");  // 3300 mV/4095
  }
  SysfsConfig config() const {
    SysfsConfig c;
    c.pwm_chip = chip;
    c.pwm_channel = 0;
    c.pwm_period_ns = 50'000;
    c.direction.sysfs_root = gpio_root;
    c.direction.line = 17;
    c.adc_device = iio;
    c.adc_channel = 0;
    c.export_timeout_ms = 50;
    return c;
  }
};

TEST(SysfsBackend, OpeningLeavesThePwmOffWithItsPeriodSet) {
  FakeSys sys;
  SysfsBackend b(sys.config());
  EXPECT_EQ(attr(sys.pwm / "enable"), "0");
  EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "0");
  EXPECT_EQ(attr(sys.pwm / "period"), "50000");
  EXPECT_EQ(attr(sys.gpio / "direction"), "low");  // an output, driven low from the start
  EXPECT_NE(b.describe().find("pwm0"), std::string::npos);
}

TEST(SysfsBackend, SignedDutyBecomesDutyCycleNanosecondsAndTheDirectionLine) {
  FakeSys sys;
  SysfsBackend b(sys.config());
  b.write({0.5, true});
  EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "25000");  // 0.5 * 50 000 ns
  EXPECT_EQ(attr(sys.pwm / "enable"), "1");
  EXPECT_EQ(attr(sys.gpio / "value"), "1");
  b.write({-0.25, true});
  EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "12500");
  EXPECT_EQ(attr(sys.gpio / "value"), "0");
  b.write({1.7, true});  // clamped to a full period, never more
  EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "50000");
  b.write({0.3, false});  // disabled: off whatever the duty
  EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "0");
  EXPECT_EQ(attr(sys.pwm / "enable"), "0");
}

// Records the duty_cycle file's content whenever the direction flips.
class SpyLine final : public DirectionLine {
 public:
  explicit SpyLine(std::filesystem::path duty) : duty_(std::move(duty)) {}
  void set(bool positive) override { flips.emplace_back(positive, attr(duty_)); }
  std::string describe() const override { return "spy"; }
  std::vector<std::pair<bool, std::string>> flips;

 private:
  std::filesystem::path duty_;
};

TEST(SysfsBackend, TheDutyIsZeroWheneverTheDirectionFlips) {
  FakeSys sys;
  auto spy = std::make_unique<SpyLine>(sys.pwm / "duty_cycle");
  auto* s = spy.get();
  SysfsBackend b(sys.config(), std::move(spy));
  b.write({0.8, true});
  b.write({-0.8, true});
  b.write({0.6, true});
  ASSERT_EQ(s->flips.size(), 3u);  // at open (positive), then the two reversals
  for (const auto& [positive, duty] : s->flips) EXPECT_EQ(duty, "0") << positive;
  EXPECT_FALSE(s->flips[1].first);
  EXPECT_TRUE(s->flips[2].first);
}

TEST(SysfsBackend, ShutdownLeavesEnableAtZero) {
  FakeSys sys;
  {
    SysfsBackend b(sys.config());
    b.write({0.9, true});
    ASSERT_EQ(attr(sys.pwm / "enable"), "1");
    b.shutdown();
    EXPECT_EQ(attr(sys.pwm / "enable"), "0");
    EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "0");
    b.write({0.9, true});
  }
  // The destructor is a shutdown too (an exception unwinding the loop still stops the motor).
  EXPECT_EQ(attr(sys.pwm / "enable"), "0");
  EXPECT_EQ(attr(sys.pwm / "duty_cycle"), "0");
}

TEST(SysfsBackend, ThePotentiometerIsReadThroughTheIioScale) {
  FakeSys sys;
  SysfsBackend b(sys.config());
  auto r = b.read(123);
  ASSERT_TRUE(r.valid) << r.error;
  EXPECT_EQ(r.time_ns, 123);
  EXPECT_NEAR(r.potentiometer_v, 2048 * 0.805860805e-3, 1e-9);  // 1.6504 V
  // A channel's own scale beats the shared one; an offset is added to the count first.
  sys.dir.write("bus/iio/devices/iio:device0/in_voltage0_scale", "1.0\n");
  sys.dir.write("bus/iio/devices/iio:device0/in_voltage0_offset", "-48\n");
  SysfsBackend b2(sys.config());
  EXPECT_NEAR(b2.read(0).potentiometer_v, 2.0, 1e-12);
}

TEST(SysfsBackend, AnUnreadableOrGarbledAdcIsAnInvalidReadingNotACrash) {
  FakeSys sys;
  SysfsBackend b(sys.config());
  sys.dir.write("bus/iio/devices/iio:device0/in_voltage0_raw", "oops\n");
  auto r = b.read(0);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.error.find("in_voltage0_raw"), std::string::npos) << r.error;
  std::filesystem::remove(sys.iio / "in_voltage0_raw");
  r = b.read(0);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.error.find("cannot open"), std::string::npos) << r.error;
}

TEST(SysfsBackend, AChannelThatDoesNotAppearAfterExportIsNamed) {
  FakeSys sys;
  auto c = sys.config();
  c.pwm_channel = 1;  // pwm1 does not exist and no kernel is there to create it
  try {
    SysfsBackend b(c);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pwm1"), std::string::npos) << e.what();
    EXPECT_EQ(attr(sys.chip / "export"), "1");  // it asked the kernel for the channel
  }
}

TEST(SysfsBackend, AMissingGpiodChipIsNamed) {
  // This kernel has no GPIO character devices: with libgpiod built in, opening the chip fails
  // naming it; without, the error says libgpiod is missing.
  FakeSys sys;
  auto c = sys.config();
  c.direction.backend = "gpiod";
  c.direction.chip = sys.dir / "gpiochip9";
  try {
    SysfsBackend b(c);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (gpiod_available()) {
      EXPECT_NE(what.find("gpiochip9"), std::string::npos) << what;
    } else {
      EXPECT_NE(what.find("libgpiod"), std::string::npos) << what;
    }
  }
  // The PWM left on by "a crashed run" was turned off before the direction line failed.
  EXPECT_EQ(attr(sys.pwm / "enable"), "0");
}

}  // namespace
}  // namespace sigtrack::motor

#include "sigtrack/motor/backend_config.hpp"

namespace sigtrack::motor {

BackendConfig load_backend_config(const config::Section& motor) {
  BackendConfig c;
  c.backend = motor.required_choice("backend", {"sim", "sysfs", "replay"});
  c.sim = load_sim_plant_config(motor.section("sim"));
  {
    const auto s = motor.section("sysfs");
    auto& f = c.sysfs;
    f.pwm_chip = s.required<std::string>("pwm_chip");
    f.pwm_channel = s.required_in_range<int>("pwm_channel", 0, 1023);
    f.pwm_period_ns = s.required_in_range<std::int64_t>("pwm_period_ns", 1000, 1'000'000'000);
    f.invert_direction = s.required<bool>("invert_direction");
    f.adc_device = s.required<std::string>("adc_device");
    f.adc_channel = s.required_in_range<int>("adc_channel", 0, 255);
    f.export_timeout_ms = s.required_in_range<int>("export_timeout_ms", 0, 60000);
    const auto g = s.section("direction_gpio");
    f.direction.backend = g.required_choice("backend", {"sysfs", "gpiod"});
    f.direction.sysfs_root = g.required<std::string>("sysfs_root");
    f.direction.chip = g.required<std::string>("chip");
    f.direction.line = g.required_in_range<int>("line", 0, 65535);
    f.direction.active_low = g.required<bool>("active_low");
  }
  {
    const auto s = motor.section("replay");
    if (auto p = s.optional_path("log")) c.replay.log = *p;
    c.replay.node = s.get("node", "");
    if (c.backend == "replay" && c.replay.log.empty())
      throw s.error("log",
                    "backend 'replay' needs motor.replay.log (a .siglog or .jsonl motor log)");
  }
  return c;
}

}  // namespace sigtrack::motor

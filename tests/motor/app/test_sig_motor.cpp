// The sig-motor executable: batch mode (simulated time), replay, config errors, and node mode over
// loopback TCP with test peers named "attention" (obeyed) and "face" (refused); SIGTERM stops it
// with the PWM off.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>

#include <cmath>
#include <mutex>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/config/deployment.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_runtime.hpp"

namespace sigtrack {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::TempDir;
constexpr clock::Nanos kMs = clock::kNanosPerMilli;

bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!cond()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);  // polling a condition, not a fixed wait
  }
  return true;
}

std::string attr(const std::filesystem::path& p) {
  auto s = testing::read_file(p);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void write_command(eventlog::EventLogWriter& w, const std::string& node, double t_s,
                   double target) {
  v1::MotorCommand c;
  const auto t = static_cast<clock::Nanos>(t_s * 1e9);
  c.mutable_header()->set_node(node);
  c.mutable_header()->set_capture_time_ns(t);
  c.set_target_yaw_deg(target);
  eventlog::write_event(w, t, c);
}

std::vector<v1::MotorState> read_states(const std::filesystem::path& path) {
  auto r = eventlog::open_log_reader(path.string());
  std::vector<v1::MotorState> out;
  while (auto rec = r->next()) {
    if (rec->type != v1::MOTOR_STATE) continue;
    out.push_back(static_cast<const v1::MotorState&>(*eventlog::parse_event(*rec)));
  }
  EXPECT_FALSE(r->error().has_value());
  return out;
}

TEST(SigMotor, HelpNamesTheBatchFlags) {
  TempDir dir("sig-motor");
  ChildProcess p("sig-motor", {"--help"}, dir.path(), "help");
  ASSERT_EQ(p.wait(20s), 0) << p.err();
  EXPECT_NE(p.out().find("--commands"), std::string::npos) << p.out();
  EXPECT_NE(p.out().find("--states-out"), std::string::npos);
}

TEST(SigMotor, AConfigErrorNamesFileLineAndKey) {
  TempDir dir("sig-motor");
  const char* src = std::getenv("SIGTRACK_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  auto text = testing::read_file(std::filesystem::path(src) / "config/motor.yaml");
  const std::string key = "    kp_duty_per_deg: ";
  const auto pos = text.find(key);
  ASSERT_NE(pos, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
  text.replace(pos + key.size(), text.find('\n', pos) - pos - key.size(), "fast");
  const auto cfg = dir.write("bad-motor.yaml", text);
  ChildProcess p("sig-motor",
                 {"--config", cfg.string(), "--states-out", (dir / "s.jsonl").string()}, dir.path(),
                 "bad");
  ASSERT_EQ(p.wait(20s), 2) << p.err();
  EXPECT_NE(p.err().find("bad-motor.yaml:" + std::to_string(line)), std::string::npos) << p.err();
  EXPECT_NE(p.err().find("motor.pid.kp_duty_per_deg"), std::string::npos) << p.err();
}

TEST(SigMotor, BatchModeTurnsToTheAttentionTargetAndRefusesOthers) {
  TempDir dir("sig-motor");
  const auto cmds = dir / "cmds.jsonl";
  {
    auto w = eventlog::open_log_writer(cmds.string());
    for (int i = 0; i < 12; ++i) {
      write_command(*w, "attention", 0.1 + 0.1 * i, 60.0);
      write_command(*w, "face", 0.15 + 0.1 * i, -60.0);  // must change nothing
    }
    w->close();
  }
  const auto out = dir / "states.jsonl";
  ChildProcess p("sig-motor",
                 {"--commands", cmds.string(), "--states-out", out.string(), "--tail", "0.5",
                  "--node.cycle_ms", "20"},
                 dir.path(), "batch");
  ASSERT_EQ(p.wait(60s), 0) << p.err();
  EXPECT_EQ(testing::field(p.out(), "refused"), "12") << p.out();
  const auto states = read_states(out);
  // 1.75 s simulated at one state per 20 ms.
  ASSERT_NEAR(static_cast<double>(states.size()), 1750.0 / 20.0, 2.0);
  for (std::size_t i = 1; i < states.size(); ++i) {
    EXPECT_EQ(states[i].header().capture_time_ns() - states[i - 1].header().capture_time_ns(),
              20 * kMs);
    EXPECT_EQ(states[i].header().node(), "motor");
    // Never a step towards the refused -60 deg.
    EXPECT_GE(states[i].body_yaw_deg(), -0.5) << i;
  }
  // 60 deg commanded at 0.1 s: within 2 % (1.2 deg) well before the end (1.75 s).
  EXPECT_NEAR(states.back().body_yaw_deg(), 60.0, 1.2);
  // The last command came at 1.2 s: 550 ms later the watchdog holds, where the body already was.
  EXPECT_EQ(states.back().mode(), v1::MOTOR_HOLDING);
  EXPECT_NEAR(states.back().target_yaw_deg(), 60.0, 1e-9);
  EXPECT_EQ(states.back().refused_commands(), 12u);
}

TEST(SigMotor, ReplayBackendRepublishesARecordedSequence) {
  TempDir dir("sig-motor");
  const auto rec = dir / "rec.jsonl";
  {
    auto w = eventlog::open_log_writer(rec.string());
    for (int i = 0; i <= 10; ++i) {
      v1::MotorState s;
      s.mutable_header()->set_node("motor");
      s.mutable_header()->set_capture_time_ns(7'000 * kMs + i * 100 * kMs);
      s.set_body_yaw_deg(i * i * 0.5);  // 0 .. 50 deg, accelerating
      eventlog::write_event(*w, 7'000 * kMs + i * 100 * kMs, s);
    }
    w->close();
  }
  const auto out = dir / "out.jsonl";
  ChildProcess p("sig-motor",
                 {"--backend", "replay", "--replay-log", rec.string(), "--states-out", out.string(),
                  "--duration", "5"},
                 dir.path(), "replay");
  ASSERT_EQ(p.wait(60s), 0) << p.err();
  const auto states = read_states(out);
  // One state per 100 ms (node.cycle_ms) from 0 to the recording's end at 1.0 s.
  ASSERT_GE(states.size(), 11u);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_EQ(states[i].header().capture_time_ns(), i * 100 * kMs);
    EXPECT_DOUBLE_EQ(states[i].body_yaw_deg(), i * i * 0.5) << i;
    EXPECT_EQ(states[i].mode(), v1::MOTOR_REPLAY);
  }
}

// Node mode: a deployment with the motor subscribed to "attention" and "face", and "viewer"
// listening to the motor.
class SigMotorNode : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("test.key", "sig-motor-node-test-key-0123456789\n");
    const auto ports = testing::free_ports(4);  // distinct
    const auto yaml = fmt::format(R"(time_master: motor
auth: {{key_file: test.key}}
nodes:
  attention: {{host: 127.0.0.1, port: {}, subscribes: []}}
  face: {{host: 127.0.0.1, port: {}, subscribes: []}}
  motor: {{host: 127.0.0.1, port: {}, subscribes: [attention, face]}}
  viewer: {{host: 127.0.0.1, port: {}, subscribes: [motor]}}
)",
                                  ports[0], ports[1], ports[2], ports[3]);
    deployment_file = dir.write("deployment.yaml", yaml);
    deployment = config::load_deployment_file(deployment_file);
    key = config::load_shared_key(deployment.auth);
    attention = runtime("attention");
    face = runtime("face");
    viewer = runtime("viewer");
    attention->start();
    attention->publisher();
    face->start();
    face->publisher();
    viewer->subscribe("motor", {v1::MOTOR_STATE},
                      [&](v1::MessageType, const std::string&, const auto& m) {
                        std::lock_guard lock(mu);
                        states.push_back(static_cast<const v1::MotorState&>(m));
                      });
    viewer->start();
  }
  void TearDown() override {
    viewer->shutdown();
    face->shutdown();
    attention->shutdown();
  }

  std::unique_ptr<node::NodeRuntime> runtime(const std::string& name) {
    node::RuntimeSettings s;
    s.node_name = name;
    s.deployment = deployment;
    s.key = key;
    s.logger =
        std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::null_sink_mt>());
    return std::make_unique<node::NodeRuntime>(s);
  }
  void command(node::NodeRuntime& rt, double target) {
    v1::MotorCommand c;
    c.set_target_yaw_deg(target);
    rt.publish_event(c, rt.clock().now_ns());
  }
  std::optional<v1::MotorState> latest() {
    std::lock_guard lock(mu);
    if (states.empty()) return std::nullopt;
    return states.back();
  }
  bool connected() {
    return attention->publisher().subscriber_count(v1::MOTOR_COMMAND) == 1 &&
           face->publisher().subscriber_count(v1::MOTOR_COMMAND) == 1 && latest().has_value();
  }

  TempDir dir{"sig-motor-node"};
  std::filesystem::path deployment_file;
  config::Deployment deployment;
  std::string key;
  std::unique_ptr<node::NodeRuntime> attention, face, viewer;
  std::mutex mu;
  std::vector<v1::MotorState> states;
};

TEST_F(SigMotorNode, ObeysAttentionRefusesFaceAndStopsCleanlyOnSigterm) {
  ChildProcess motor("sig-motor",
                     {"--deployment", deployment_file.string(), "--node.cycle_ms", "20"},
                     dir.path(), "motor");
  ASSERT_TRUE(wait_until([&] { return connected(); }, 20s)) << motor.err();

  // Face commands -60 deg: refused, the body does not move.
  ASSERT_TRUE(wait_until(
      [&] {
        command(*face, -60.0);
        const auto s = latest();
        return s && s->refused_commands() >= 10;
      },
      10s))
      << motor.err();
  {
    const auto s = latest();
    EXPECT_NEAR(s->body_yaw_deg(), 0.0, 0.5);  // pot noise and a count of quantisation
    EXPECT_EQ(s->mode(), v1::MOTOR_IDLE);
    EXPECT_EQ(s->pwm_duty(), 0.0);
  }

  // Attention commands 40 deg while face keeps commanding -60: the body turns to 40.
  ASSERT_TRUE(wait_until(
      [&] {
        command(*attention, 40.0);
        command(*face, -60.0);
        const auto s = latest();
        return s && s->mode() == v1::MOTOR_TRACKING && std::fabs(s->body_yaw_deg() - 40.0) < 1.2;
      },
      10s))
      << motor.err();
  {
    std::lock_guard lock(mu);
    // The states come at the configured 50 Hz, stamped with the reading time, in order.
    std::vector<clock::Nanos> dt;
    for (std::size_t i = 1; i < states.size(); ++i)
      dt.push_back(states[i].header().capture_time_ns() - states[i - 1].header().capture_time_ns());
    ASSERT_GT(dt.size(), 10u);
    std::sort(dt.begin(), dt.end());
    EXPECT_NEAR(static_cast<double>(dt[dt.size() / 2]) / kMs, 20.0, 5.0);
    EXPECT_GT(dt.front(), 0);
    // Never towards face's -60 deg.
    for (const auto& s : states) EXPECT_GT(s.body_yaw_deg(), -1.0);
  }

  motor.signal(SIGTERM);
  ASSERT_EQ(motor.wait(10s), 0) << motor.err();
  EXPECT_NE(motor.err().find("PWM off, output disabled"), std::string::npos) << motor.err();
  const auto refused = testing::field(motor.out(), "refused");
  ASSERT_TRUE(refused.has_value()) << motor.out();
  EXPECT_GE(std::stoi(*refused), 10);
  // Refusals are logged, but rate limited: one line a second at most, not one per command.
  std::size_t lines = 0;
  for (auto p = motor.err().find("refused a motor command from peer 'face'");
       p != std::string::npos;
       p = motor.err().find("refused a motor command from peer 'face'", p + 1))
    ++lines;
  EXPECT_GE(lines, 1u);
  EXPECT_LT(lines, static_cast<std::size_t>(std::stoi(*refused)));
}

TEST_F(SigMotorNode, SysfsBackendStopsOnALostPotentiometerAndLeavesEnableAtZero) {
  // A temp dir laid out like sysfs: pwmchip0/pwm0, gpio17, an IIO ADC reading mid-scale (0 deg).
  dir.write("sys/class/pwm/pwmchip0/export", "");
  for (const char* f : {"period", "duty_cycle", "enable"})
    dir.write(std::string("sys/class/pwm/pwmchip0/pwm0/") + f, "0\n");
  dir.write("sys/class/gpio/export", "");
  dir.write("sys/class/gpio/gpio17/direction", "in\n");
  dir.write("sys/class/gpio/gpio17/value", "0\n");
  dir.write("sys/iio/in_voltage0_raw", "2048\n");
  dir.write("sys/iio/in_voltage_scale", "0.805860805\n");
  const auto pwm = dir / "sys/class/pwm/pwmchip0/pwm0";
  ChildProcess motor(
      "sig-motor",
      {"--deployment", deployment_file.string(), "--backend", "sysfs", "--motor.sysfs.pwm_chip",
       (dir / "sys/class/pwm/pwmchip0").string(), "--motor.sysfs.direction_gpio.sysfs_root",
       (dir / "sys/class/gpio").string(), "--motor.sysfs.adc_device", (dir / "sys/iio").string()},
      dir.path(), "motor-sysfs");
  ASSERT_TRUE(wait_until([&] { return connected(); }, 20s)) << motor.err();
  // The "body" never moves (the ADC file is constant): the controller drives the PWM on.
  ASSERT_TRUE(wait_until(
      [&] {
        command(*attention, 30.0);
        return attr(pwm / "enable") == "1";
      },
      10s))
      << motor.err();
  EXPECT_EQ(attr(pwm / "period"), "50000");
  EXPECT_NE(attr(pwm / "duty_cycle"), "0");
  EXPECT_EQ(attr(dir / "sys/class/gpio/gpio17/value"), "1");  // towards positive yaw
  // The wiper wire breaks (the ADC reads 0 counts): PWM off at once and an error state published.
  dir.write("sys/iio/in_voltage0_raw", "0\n");
  ASSERT_TRUE(wait_until(
      [&] {
        command(*attention, 30.0);
        const auto s = latest();
        return s && s->mode() == v1::MOTOR_ERROR;
      },
      10s))
      << motor.err();
  EXPECT_EQ(attr(pwm / "enable"), "0");
  EXPECT_EQ(attr(pwm / "duty_cycle"), "0");
  EXPECT_NE(latest()->error().find("valid band"), std::string::npos) << latest()->error();
  EXPECT_EQ(latest()->pwm_duty(), 0.0);
  motor.signal(SIGTERM);
  ASSERT_EQ(motor.wait(10s), 0) << motor.err();
  EXPECT_EQ(attr(pwm / "enable"), "0");
  EXPECT_EQ(attr(pwm / "duty_cycle"), "0");
}

}  // namespace
}  // namespace sigtrack

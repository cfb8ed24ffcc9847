// sig-motor: the Motor Control module (paper 1 §3: "activated by Focus-of-Attention module and
// generates PWM signals to DC motors. It also sends a motor event consisting of motor direction")
// as a daemon or an offline tool.
//
//   sig-motor                                        node: obeys attention, publishes MotorState
//   sig-motor --motor.backend sysfs                  the same on real Linux PWM + IIO ADC
//   sig-motor --backend replay --replay-log run.siglog   publishes a recording's body yaw
//   sig-motor --commands cmds.jsonl --states-out states.jsonl   batch: simulated time, no network
//
// The controller is motor/control, the body motor/backends; this file wires them to the transport
// (or to event logs) and keeps the safety promises: PWM off on SIGINT/SIGTERM, on a lost sensor,
// and whenever the loop leaves.
#include <cmath>
#include <mutex>
#include <optional>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/motor/backend.hpp"
#include "sigtrack/motor/command_gate.hpp"
#include "sigtrack/motor/control_config.hpp"
#include "sigtrack/motor/controller.hpp"
#include "sigtrack/motor/velocity_estimator.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
using motor::ControlMode;

struct Options {
  std::string backend;     // overrides motor.backend
  std::string replay_log;  // overrides motor.replay.log
  std::string commands;    // batch: MotorCommand log
  std::string states_out;  // batch: MotorState log
  double tail_s = 2.0;     // batch: simulated time after the last command
  double duration_s = -1;  // batch: total simulated time (overrides tail_s)
};

struct Settings {
  std::string command_from;
  double refused_log_interval_ms = 1000;
  motor::ControlLoopConfig control;
  motor::BackendConfig backend;
};

Settings load_settings(node::NodeContext& ctx, const Options& o) {
  const auto m = ctx.params().section("motor");
  Settings s;
  s.command_from = m.required<std::string>("command_from");
  if (s.command_from.empty()) throw m.error("command_from", "must name the attention node");
  s.refused_log_interval_ms = m.required_in_range<double>("refused_log_interval_ms", 0.0, 3.6e6);
  s.control = motor::load_control_config(m);
  s.backend = motor::load_backend_config(m);
  if (!o.backend.empty()) {
    if (o.backend != "sim" && o.backend != "sysfs" && o.backend != "replay")
      throw std::invalid_argument("--backend must be sim, sysfs or replay, not '" + o.backend +
                                  "'");
    s.backend.backend = o.backend;
  }
  if (!o.replay_log.empty()) s.backend.replay.log = o.replay_log;
  if (s.backend.backend == "replay" && s.backend.replay.log.empty())
    throw std::invalid_argument("the replay backend needs --replay-log FILE (or motor.replay.log)");
  ctx.check_params();
  return s;
}

v1::MotorMode wire_mode(ControlMode mode) {
  switch (mode) {
    case ControlMode::kIdle:
      return v1::MOTOR_IDLE;
    case ControlMode::kTracking:
      return v1::MOTOR_TRACKING;
    case ControlMode::kHolding:
      return v1::MOTOR_HOLDING;
    case ControlMode::kError:
      return v1::MOTOR_ERROR;
    case ControlMode::kReplay:
      return v1::MOTOR_REPLAY;
  }
  return v1::MOTOR_MODE_UNSPECIFIED;
}

v1::MotorState state_of(const motor::ControllerOutput& out, std::uint64_t refused) {
  v1::MotorState s;
  s.set_body_yaw_deg(out.yaw_deg);
  s.set_velocity_deg_s(out.velocity_deg_s);
  s.set_pwm_duty(out.pwm.enabled ? out.pwm.duty : 0.0);
  s.set_target_yaw_deg(out.target_deg);
  s.set_mode(wire_mode(out.mode));
  s.set_error(out.error);
  s.set_setpoint_yaw_deg(out.setpoint_deg);
  s.set_potentiometer_v(out.potentiometer_v);
  s.set_refused_commands(refused);
  return s;
}

v1::MotorState state_of(const motor::ReplaySample& r, std::uint64_t refused) {
  v1::MotorState s;
  s.set_body_yaw_deg(r.yaw_deg);
  s.set_velocity_deg_s(r.velocity_deg_s);
  s.set_pwm_duty(r.pwm_duty);
  s.set_target_yaw_deg(r.target_yaw_deg);
  s.set_setpoint_yaw_deg(r.yaw_deg);
  s.set_mode(v1::MOTOR_REPLAY);
  s.set_refused_commands(refused);
  return s;
}

// One control period: the reading, the controller, the PWM. Returns the state to publish and
// its capture time (the reading's). Logs mode changes.
class Loop {
 public:
  Loop(const Settings& s, motor::MotorBackend& backend, spdlog::logger& log)
      : backend_(backend),
        controller_(s.control.controller),
        velocity_(s.control.state_velocity_window_ms),
        log_(log) {}

  void command(double target_deg, clock::Nanos t) {
    if (!std::isfinite(target_deg)) {
      log_.warn("ignored a motor command with a non-finite target");
      return;
    }
    controller_.command(target_deg, t);
  }

  std::pair<v1::MotorState, clock::Nanos> step(clock::Nanos now, std::uint64_t refused) {
    if (!backend_.drives()) {
      const auto r = backend_.replay(now);
      ended_ = r->ended;
      return {state_of(*r, refused), now};
    }
    const auto reading = backend_.read(now);
    const auto& out = controller_.step(reading);
    try {
      backend_.write(out.pwm);
    } catch (...) {
      backend_.shutdown();
      throw;
    }
    if (out.mode != last_mode_) {
      if (out.mode == ControlMode::kError)
        log_.error("PWM off: {}", out.error);
      else if (out.mode == ControlMode::kHolding)
        log_.warn("no command for {} ms: holding at {:.1f} deg", controller_.config().watchdog_ms,
                  out.target_deg);
      else
        log_.info("mode {} (target {:.1f} deg)", motor::to_string(out.mode), out.target_deg);
      last_mode_ = out.mode;
    }
    auto state = state_of(out, refused);
    if (reading.valid) {
      velocity_.add(reading.time_ns, out.yaw_deg);
      state.set_velocity_deg_s(velocity_.velocity_deg_s());
    } else {
      velocity_.reset();
      state.set_velocity_deg_s(0.0);
    }
    return {state, reading.time_ns};
  }

  void disable() {
    backend_.shutdown();
    controller_.disable();
  }
  bool ended() const { return ended_; }
  const motor::PositionController& controller() const { return controller_; }

 private:
  motor::MotorBackend& backend_;
  motor::PositionController controller_;
  motor::VelocityEstimator velocity_;
  spdlog::logger& log_;
  ControlMode last_mode_ = ControlMode::kIdle;
  bool ended_ = false;
};

struct TimedCommand {
  clock::Nanos time_ns;
  std::string node;
  double target_deg;
};

std::vector<TimedCommand> read_commands(const std::string& path) {
  auto reader = eventlog::open_log_reader(path);
  std::vector<TimedCommand> out;
  while (auto rec = reader->next()) {
    if (rec->type != v1::MOTOR_COMMAND) continue;
    const auto msg = eventlog::parse_event(*rec);
    const auto& c = static_cast<const v1::MotorCommand&>(*msg);
    out.push_back({c.header().capture_time_ns(), c.header().node(), c.target_yaw_deg()});
  }
  if (reader->error()) throw std::runtime_error("--commands: " + reader->error()->message());
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; });
  return out;
}

clock::Nanos ms_ns(double ms) { return static_cast<clock::Nanos>(ms * clock::kNanosPerMilli); }

// Offline: simulated time from 0, as fast as the CPU allows, commands from a log (the command
// gate applies to their header's node), states to a log.
int run_batch(node::NodeContext& ctx, const Settings& s, const Options& o) {
  if (o.states_out.empty()) {
    ctx.log().error("batch mode needs --states-out FILE (.jsonl or .siglog)");
    return 2;
  }
  const auto commands =
      o.commands.empty() ? std::vector<TimedCommand>{} : read_commands(o.commands);
  const clock::Nanos period = ms_ns(s.control.period_ms);
  const clock::Nanos cycle = ms_ns(ctx.cycle_ms());
  clock::Nanos end = 0;
  if (o.duration_s >= 0) {
    end = static_cast<clock::Nanos>(o.duration_s * clock::kNanosPerSecond);
  } else {
    end = (commands.empty() ? 0 : commands.back().time_ns) +
          static_cast<clock::Nanos>(o.tail_s * clock::kNanosPerSecond);
  }
  auto backend = motor::open_motor_backend(s.backend, s.control.controller.potentiometer, 0);
  ctx.log().info("batch: {}; {} commands, {:.2f} s simulated", backend->describe(), commands.size(),
                 static_cast<double>(end) / clock::kNanosPerSecond);
  Loop loop(s, *backend, ctx.log());
  motor::CommandGate gate(s.command_from, ms_ns(s.refused_log_interval_ms));
  auto writer = eventlog::open_log_writer(o.states_out);
  std::size_t next = 0;
  std::uint64_t sequence = 0;
  clock::Nanos next_publish = 0;
  for (clock::Nanos t = 0; t <= end; t += period) {
    for (; next < commands.size() && commands[next].time_ns <= t; ++next) {
      const auto& c = commands[next];
      const auto d = gate.check(c.node, c.node, t);
      if (d.accept) {
        loop.command(c.target_deg, c.time_ns);
      } else if (d.log_now) {
        ctx.log().warn("refused a motor command from {}: only '{}' may command the motor", d.sender,
                       s.command_from);
      }
    }
    auto [state, capture] = loop.step(t, gate.refused());
    if (t >= next_publish) {
      auto* h = state.mutable_header();
      h->set_node(ctx.name());
      h->set_sequence(++sequence);
      h->set_capture_time_ns(capture);
      h->set_local_capture_time_ns(capture);
      eventlog::write_event(*writer, capture, state);
      next_publish += cycle;
    }
    if (loop.ended()) break;
  }
  loop.disable();
  writer->close();
  const auto& st = loop.controller().stats();
  const auto& last = loop.controller().last();
  fmt::print(
      "states={} commands_applied={} commands_deferred={} refused={} watchdog_holds={} "
      "sensor_errors={} final_yaw_deg={:.3f}\n",
      sequence, st.commands_applied, st.commands_deferred, gate.refused(), st.watchdog_holds,
      st.sensor_errors, last.yaw_deg);
  return 0;
}

int run_node(node::NodeContext& ctx, const Settings& s) {
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  const auto* me = rt.deployment().find(ctx.name());
  if (me == nullptr) {
    ctx.log().error("node '{}' is not in the deployment file", ctx.name());
    return 2;
  }
  if (std::find(me->subscribes.begin(), me->subscribes.end(), s.command_from) ==
      me->subscribes.end()) {
    ctx.log().error(
        "motor.command_from is '{}', but the deployment's nodes.{}.subscribes does not list it: "
        "no command could ever arrive",
        s.command_from, ctx.name());
    return 2;
  }
  auto& clk = rt.clock();
  std::mutex mu;
  motor::CommandGate gate(s.command_from, ms_ns(s.refused_log_interval_ms));
  std::optional<std::pair<double, clock::Nanos>> pending;  // latest wins
  // Every subscribed node is heard, so that a command from the wrong one is refused and logged
  // rather than silently never received.
  for (const auto& peer : me->subscribes) {
    rt.subscribe(
        peer, {v1::MOTOR_COMMAND},
        [&, peer](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
          const auto& c = static_cast<const v1::MotorCommand&>(m);
          const auto now = clk.now_ns();
          std::lock_guard lock(mu);
          const auto d = gate.check(peer, c.header().node(), now);
          if (d.accept) {
            pending = {c.target_yaw_deg(), now};
          } else if (d.log_now) {
            ctx.log().warn(
                "refused a motor command from {}: only '{}' may command the motor{}", d.sender,
                s.command_from,
                d.refused_unlogged > 1
                    ? fmt::format(" ({} refused since the last report)", d.refused_unlogged)
                    : "");
          }
        });
  }
  rt.publisher();
  rt.start();
  rt.set_cycle_time_ms(s.control.period_ms);

  const clock::Nanos period = ms_ns(s.control.period_ms);
  const clock::Nanos cycle = ms_ns(ctx.cycle_ms());
  const clock::Nanos t0 = clk.now_ns();
  auto backend = motor::open_motor_backend(s.backend, s.control.controller.potentiometer, t0);
  ctx.log().info("{}; commands only from '{}'; motor state every {} ms", backend->describe(),
                 s.command_from, ctx.cycle_ms());
  Loop loop(s, *backend, ctx.log());
  std::uint64_t published = 0;
  clock::Nanos next_tick = t0;
  clock::Nanos next_publish = t0;
  int status = 0;
  try {
    while (!rt.stop_requested()) {
      const auto now = clk.now_ns();
      std::uint64_t refused = 0;
      {
        std::lock_guard lock(mu);
        if (pending) loop.command(pending->first, pending->second);
        pending.reset();
        refused = gate.refused();
      }
      auto [state, capture] = loop.step(now, refused);
      if (now >= next_publish) {
        rt.publish_event(state, capture);
        ++published;
        next_publish += cycle;
        if (next_publish <= now) next_publish = now + cycle;  // after a stall: no burst
      }
      if (loop.ended()) {
        ctx.log().info("end of the replayed recording");
        break;
      }
      next_tick += period;
      if (next_tick <= clk.now_ns()) next_tick = clk.now_ns();  // overran: do not catch up
      clk.sleep_until_ns(next_tick);
    }
  } catch (const std::exception& e) {
    ctx.log().error("stopping: {}", e.what());
    status = 1;
  }
  // Safety: PWM off and disabled before anything else, then a last state saying so.
  loop.disable();
  {
    v1::MotorState last = state_of(loop.controller().last(), gate.refused());
    last.set_pwm_duty(0.0);
    last.set_mode(backend->drives() ? v1::MOTOR_IDLE : v1::MOTOR_REPLAY);
    rt.publish_event(last, clk.now_ns());
    ++published;
  }
  ctx.log().info("stopping: PWM off, output disabled");
  rt.shutdown();
  const auto& st = loop.controller().stats();
  fmt::print(
      "states={} commands_accepted={} commands_applied={} refused={} watchdog_holds={} "
      "sensor_errors={}\n",
      published, gate.accepted(), st.commands_applied, gate.refused(), st.watchdog_holds,
      st.sensor_errors);
  return status;
}

int run(node::NodeContext& ctx, const Options& o) {
  const Settings s = load_settings(ctx, o);
  const bool batch = !o.commands.empty() || !o.states_out.empty();
  return batch ? run_batch(ctx, s, o) : run_node(ctx, s);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-motor";
  program.node = "motor";
  program.summary =
      "sig-motor: turns SIG's body to the attention node's target (PID + trapezoidal profile on "
      "the potentiometer) and publishes the body yaw";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--backend", o.backend, "sim, sysfs or replay (default: motor.backend)");
    app.add_option("--replay-log", o.replay_log,
                   "Motor log (.siglog/.jsonl of MotorState) for the replay backend");
    app.add_option("--commands", o.commands,
                   "Batch mode: MotorCommand log (.jsonl/.siglog), times = header capture times");
    app.add_option("--states-out", o.states_out,
                   "Batch mode: write MotorState here (.jsonl/.siglog), no network");
    app.add_option("--tail", o.tail_s, "Batch mode: seconds simulated after the last command")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--duration", o.duration_s, "Batch mode: seconds simulated in all")
        ->check(CLI::NonNegativeNumber);
  };
  program.run = [&](node::NodeContext& ctx) { return run(ctx, o); };
  return node::run_node_main(argc, argv, program);
}

// sig-attention: the Focus-of-Attention module (paper 1 §4.4, paper 2 §3.6) as a daemon or an
// offline tool.
//
//   sig-attention                                   live: association's snapshots and the motor's
//                                                   state in, a motor command per snapshot out
//   sig-attention --input snapshots.jsonl [--motor-log states.jsonl] --commands-out cmds.jsonl
//                 [--timeline-out timeline.jsonl]   batch, no network; prints the focus timeline
//
// The algorithm is attention/focus; this file only wires the snapshots, the motor states and the
// transport (or the event logs). The log says every focus change and its rule at info level.
#include <algorithm>
#include <fstream>
#include <mutex>
#include <optional>

#include "sigtrack/attention/attention_config.hpp"
#include "sigtrack/attention/focus_controller.hpp"
#include "sigtrack/attention/focus_timeline.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;

struct Options {
  std::string input;
  std::string motor_log;
  std::string commands_out;
  std::string timeline_out;
};

// The motor's view of a state; nothing for a motor in error (its yaw reading is not the body).
std::optional<attention::MotorView> motor_view(const v1::MotorState& s) {
  if (s.mode() == v1::MOTOR_ERROR) return std::nullopt;
  return attention::MotorView{s.body_yaw_deg(), s.velocity_deg_s()};
}

void log_decision(spdlog::logger& log, const attention::FocusDecision& d, attention::Rule& last) {
  const double t_s = static_cast<double>(d.time_ns) / 1e9;
  if (d.changed) {
    log.info("{:.2f} s: focus {} -> {} ({}), target {:.1f} deg [{}] {}", t_s,
             d.previous_focus_stream_id, d.focus_stream_id, attention::to_string(d.focus_class),
             d.target_yaw_deg, attention::rule_name(d.rule), d.reason);
  } else if (d.rule != last) {
    log.debug("{:.2f} s: [{}] {}", t_s, attention::rule_name(d.rule), d.reason);
  }
  last = d.rule;
}

struct TimedMotor {
  clock::Nanos time_ns;
  attention::MotorView view;
};

int run_batch(node::NodeContext& ctx, const Options& o, const attention::AttentionConfig& cfg) {
  if (o.commands_out.empty())
    throw std::invalid_argument(
        "batch mode: --input needs --commands-out FILE (.jsonl or .siglog)");
  std::vector<v1::StreamSnapshot> snapshots;
  std::vector<TimedMotor> motor;
  const auto read = [&](const std::string& path, bool snapshots_too) {
    auto reader = eventlog::open_log_reader(path);
    while (auto rec = reader->next()) {
      if (rec->type == v1::STREAM_SNAPSHOT && snapshots_too) {
        auto msg = eventlog::parse_event(*rec);
        snapshots.push_back(static_cast<const v1::StreamSnapshot&>(*msg));
      } else if (rec->type == v1::MOTOR_STATE) {
        auto msg = eventlog::parse_event(*rec);
        const auto& s = static_cast<const v1::MotorState&>(*msg);
        if (const auto v = motor_view(s)) motor.push_back({s.header().capture_time_ns(), *v});
      }
    }
    if (reader->error()) throw std::runtime_error(reader->error()->message());
  };
  read(o.input, true);
  if (!o.motor_log.empty()) read(o.motor_log, false);
  const auto by_time = [](const auto& a, const auto& b) { return a.time_ns < b.time_ns; };
  std::stable_sort(motor.begin(), motor.end(), by_time);
  std::stable_sort(snapshots.begin(), snapshots.end(), [](const auto& a, const auto& b) {
    return a.header().capture_time_ns() < b.header().capture_time_ns();
  });
  ctx.log().info("{}: {} stream snapshots; {} motor states", o.input, snapshots.size(),
                 motor.size());

  attention::FocusController controller(cfg);
  attention::FocusTimeline timeline;
  auto writer = eventlog::open_log_writer(o.commands_out);
  std::size_t next_motor = 0;
  std::uint64_t sequence = 0;
  attention::Rule last = v1::MotorCommand::RULE_UNSPECIFIED;
  for (const auto& snap : snapshots) {
    const clock::Nanos t = snap.header().capture_time_ns();
    while (next_motor < motor.size() && motor[next_motor].time_ns <= t)
      controller.on_motor_state(motor[next_motor++].view);
    const auto d = controller.decide(snap, t);
    log_decision(ctx.log(), d, last);
    auto cmd = attention::to_motor_command(d);
    auto& h = *cmd.mutable_header();
    h.set_node(ctx.name());
    h.set_sequence(++sequence);
    h.set_capture_time_ns(t);
    h.set_local_capture_time_ns(t);
    eventlog::write_event(*writer, t, cmd);
    timeline.add(cmd, t);
  }
  writer->close();
  if (!o.timeline_out.empty()) {
    std::ofstream out(o.timeline_out);
    if (!out) throw std::runtime_error("cannot write --timeline-out " + o.timeline_out);
    attention::write_timeline_jsonl(out, timeline.segments());
  }
  std::fputs(attention::timeline_table(timeline.segments()).c_str(), stdout);
  ctx.log().info("{} motor commands to {}; {} focus changes", sequence, o.commands_out,
                 timeline.changes());
  return 0;
}

int run_node(node::NodeContext& ctx, const attention::AttentionConfig& cfg) {
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  std::mutex mu;  // the controller is fed from two subscriptions' I/O threads
  attention::FocusController controller(cfg);
  attention::Rule last = v1::MotorCommand::RULE_UNSPECIFIED;
  rt.subscribe("motor", {v1::MOTOR_STATE},
               [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                 const auto v = motor_view(static_cast<const v1::MotorState&>(m));
                 if (!v) return;
                 std::lock_guard lock(mu);
                 controller.on_motor_state(*v);
               });
  // One command per snapshot: association's 100 ms sync keeps sig-motor's 500 ms watchdog fed;
  // when association falls silent, so does attention, and the motor holds (its watchdog).
  rt.subscribe("association", {v1::STREAM_SNAPSHOT},
               [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                 const auto& snap = static_cast<const v1::StreamSnapshot&>(m);
                 v1::MotorCommand cmd;
                 {
                   std::lock_guard lock(mu);
                   const auto d = controller.decide(snap, snap.header().capture_time_ns());
                   log_decision(rt.log(), d, last);
                   cmd = attention::to_motor_command(d);
                 }
                 rt.publish_event(cmd, rt.clock().now_ns());
               });
  rt.start();
  ctx.log().info("focus of attention: priority [{}, {}, {}], hold {:.0f} ms",
                 attention::to_string(cfg.priority[0]), attention::to_string(cfg.priority[1]),
                 attention::to_string(cfg.priority[2]), cfg.focus_hold_ms);
  rt.wait_for_stop();
  rt.shutdown();
  return 0;
}

int run(node::NodeContext& ctx, const Options& o) {
  const auto cfg = attention::load_attention_config(ctx.params().section("attention"));
  ctx.check_params();
  if (!o.input.empty()) return run_batch(ctx, o, cfg);
  if (!o.commands_out.empty() || !o.motor_log.empty() || !o.timeline_out.empty())
    throw std::invalid_argument(
        "--commands-out, --motor-log and --timeline-out are for batch mode: give --input too");
  return run_node(ctx, cfg);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-attention";
  program.node = "attention";
  program.summary =
      "sig-attention: focus of attention from stream snapshots (sound > associated > visual, "
      "paper 1 4.4 steps 1-4), motor commands out";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--input", o.input,
                   "Batch mode: stream snapshots (.jsonl or .siglog, e.g. sig-association's "
                   "output); motor states in it are used too");
    app.add_option("--motor-log", o.motor_log, "Batch mode: motor states (.jsonl or .siglog)");
    app.add_option("--commands-out", o.commands_out,
                   "Batch mode: write the motor commands here (.jsonl or .siglog)");
    app.add_option("--timeline-out", o.timeline_out,
                   "Batch mode: write the focus timeline here (JSON lines, one segment a line)");
  };
  program.run = [&](node::NodeContext& ctx) { return run(ctx, o); };
  return node::run_node_main(argc, argv, program);
}

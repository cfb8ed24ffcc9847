// sig-association: the Association module (paper 1 §4.3, paper 2 §3.5) as a daemon or an
// offline tool.
//
//   sig-association                                   node: subscribes to the nodes the deployment
//                                                     names, publishes a stream snapshot per tick
//   sig-association --input events.siglog --snapshots-out streams.jsonl
//                                                     batch: event logs in, snapshots out, no
//                                                     network
//   sig-association --input sound.jsonl --input face.jsonl --motor-log motor.jsonl --snapshots-out
//   s.jsonl
//
// The algorithm is association/engine; this file only wires the event logs or the transport to it.
#include <algorithm>
#include <chrono>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "sigtrack/association/association_config.hpp"
#include "sigtrack/association/association_engine.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;

struct Options {
  std::vector<std::string> inputs;
  std::vector<std::string> motor_logs;
  std::string snapshots_out;
  std::string batch_clock = "arrival";
};

// One input log, read a record ahead, for a merge by arrival time.
struct Head {
  std::unique_ptr<eventlog::EventLogReader> reader;
  std::optional<eventlog::EventRecord> record;
  void next() { record = reader->next(); }
};

// The header of the event types the module takes (nullptr for others).
const v1::Header* header_of(v1::MessageType type, const google::protobuf::Message& m) {
  switch (type) {
    case v1::SOUND_EVENT:
      return &static_cast<const v1::SoundEvent&>(m).header();
    case v1::FACE_FRAME:
      return &static_cast<const v1::FaceFrame&>(m).header();
    case v1::SPEAKER_EVENT:
      return &static_cast<const v1::SpeakerEvent&>(m).header();
    case v1::STEREO_FRAME:
      return &static_cast<const v1::StereoFrame&>(m).header();
    case v1::MOTOR_STATE:
      return &static_cast<const v1::MotorState&>(m).header();
    default:
      return nullptr;
  }
}

// `log:x.siglog` or a bare path.
std::string log_path(const std::string& uri) {
  return uri.rfind("log:", 0) == 0 ? uri.substr(4) : uri;
}

const std::vector<v1::MessageType> kTopics{v1::SOUND_EVENT, v1::FACE_FRAME, v1::SPEAKER_EVENT,
                                           v1::STEREO_FRAME, v1::MOTOR_STATE};

int run_batch(node::NodeContext& ctx, const Options& o, association::AssociationEngine& engine) {
  if (o.snapshots_out.empty()) {
    ctx.log().error("batch mode needs --snapshots-out FILE (.jsonl or .siglog)");
    return 2;
  }
  const bool by_capture = o.batch_clock == "capture";
  std::vector<Head> heads;
  for (const auto& path : o.inputs)
    heads.push_back(Head{eventlog::open_log_reader(log_path(path)), {}});
  for (const auto& path : o.motor_logs) heads.push_back(Head{eventlog::open_log_reader(path), {}});
  for (auto& h : heads) h.next();
  auto writer = eventlog::open_log_writer(o.snapshots_out);

  std::vector<v1::StreamSnapshot> snapshots;
  std::uint64_t sequence = 0;
  std::uint64_t records = 0;
  const auto delay_ns = engine.intake().delay_ns();
  auto emit = [&] {
    for (auto& s : snapshots) {
      s.mutable_header()->set_node(ctx.name());
      s.mutable_header()->set_sequence(++sequence);
      eventlog::write_event(*writer, s.header().capture_time_ns() + delay_ns, s);
    }
    snapshots.clear();
  };
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_progress = wall_start;
  association::Nanos now = std::numeric_limits<association::Nanos>::min();
  for (;;) {
    // The earliest arrival among the inputs (ties: input order).
    Head* next = nullptr;
    for (auto& h : heads)
      if (h.record &&
          (next == nullptr || h.record->arrival_time_ns < next->record->arrival_time_ns))
        next = &h;
    if (next == nullptr) break;
    const eventlog::EventRecord rec = std::move(*next->record);
    next->next();
    ++records;
    const auto msg = eventlog::parse_event(rec);
    if (!msg) continue;
    const v1::Header* header = header_of(rec.type, *msg);
    engine.add(rec.type, *msg);  // other types are ignored; too-late events are counted
    // Batch clock: the record's arrival (the recorder's or simulator's), or the latest capture.
    const association::Nanos t =
        by_capture && header != nullptr ? header->capture_time_ns() : rec.arrival_time_ns;
    now = std::max(now, t);
    engine.advance(now, snapshots);
    emit();
    const auto wall = std::chrono::steady_clock::now();
    if (wall - last_progress >= std::chrono::seconds(5)) {
      last_progress = wall;
      ctx.log().info("{} records, {:.1f} s of events processed, {} snapshots", records,
                     static_cast<double>(now) * 1e-9, sequence);
    }
  }
  for (const auto& h : heads)
    if (h.reader->error()) ctx.log().warn("{}", h.reader->error()->message());
  engine.finish(snapshots);
  emit();
  writer->close();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const auto st = engine.stats();
  ctx.log().info(
      "end of input: {} records, {} observations ({} too late, {} with the body yaw flagged, {} "
      "sound events heard while the motor ran dropped, {} more that no confirmed stream took), "
      "{} streams started, {} associations made "
      "({} merges, {} dissolved), {} snapshots to {} in {:.2f} s ({:.0f} records/s)",
      records, st.intake.released, st.intake.too_late, st.intake.yaw_flagged, st.intake.motor_noise,
      st.formation.not_joined, st.formation.streams_started, st.association.associations_made,
      st.association.merges, st.association.dissolved, st.snapshots, o.snapshots_out, wall_s,
      wall_s > 0 ? static_cast<double>(records) / wall_s : 0.0);
  return 0;
}

int run_node(node::NodeContext& ctx, association::AssociationEngine& engine) {
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  std::mutex mutex;
  const auto* self = rt.deployment().find(ctx.name());
  if (self == nullptr || self->subscribes.empty())
    ctx.log().warn("the deployment names no nodes for '{}' to subscribe to", ctx.name());
  else
    for (const auto& peer : self->subscribes)
      rt.subscribe(
          peer, kTopics,
          [&](v1::MessageType type, const std::string&, const google::protobuf::Message& m) {
            const std::lock_guard lock(mutex);
            engine.add(type, m);
          });
  rt.start();
  const auto interval =
      std::chrono::duration<double, std::milli>(engine.settings().association.sync_interval_ms);
  std::vector<v1::StreamSnapshot> snapshots;
  std::uint64_t last_too_late = 0;
  for (;;) {
    const auto local_now = rt.clock().now_ns();
    const auto master_now = rt.master_time(local_now).master_ns;
    {
      const std::lock_guard lock(mutex);
      engine.advance(master_now, snapshots);
    }
    for (auto& s : snapshots) {
      const auto tick = s.header().capture_time_ns();
      rt.stamp(*s.mutable_header(), v1::STREAM_SNAPSHOT, local_now);
      s.mutable_header()->set_capture_time_ns(tick);  // the world as of the tick, not "now"
      rt.publisher().publish(s);
    }
    if (!snapshots.empty() && snapshots.back().too_late_events() > last_too_late) {
      ctx.log().warn("{} events came later than the {} ms delay and were dropped (total {})",
                     snapshots.back().too_late_events() - last_too_late,
                     engine.settings().intake.delay_ms, snapshots.back().too_late_events());
      last_too_late = snapshots.back().too_late_events();
    }
    snapshots.clear();
    // Sleep to the next tick's processing time (tick + delay), at most one interval.
    auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(interval);
    if (const auto next = engine.next_tick_ns()) {
      const auto due_ns = *next + engine.intake().delay_ns() - master_now;
      wait = std::clamp(std::chrono::milliseconds(due_ns / 1'000'000 + 1),
                        std::chrono::milliseconds(1), wait);
    }
    if (rt.wait_for_stop(wait)) break;
  }
  rt.shutdown();
  return 0;
}

int run(node::NodeContext& ctx, const Options& o) {
  const auto params = ctx.params();
  const auto settings = association::load_association_settings(params.section("association"));
  ctx.check_params();
  if (o.batch_clock != "arrival" && o.batch_clock != "capture")
    throw std::invalid_argument("--batch-clock: expected arrival or capture, got '" +
                                o.batch_clock + "'");
  association::AssociationEngine engine(settings);
  if (!o.inputs.empty() || !o.motor_logs.empty()) return run_batch(ctx, o, engine);
  return run_node(ctx, engine);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-association";
  program.node = "association";
  program.summary =
      "sig-association: streams from sound, face, speaker, stereo and motor events, and their "
      "association (paper 1 4.3, paper 2 3.5)";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--input", o.inputs,
                   "Batch mode: an event log (.siglog or .jsonl; repeat for several, merged by "
                   "arrival time), e.g. sig-scene's events.siglog or the sensor nodes' "
                   "--events-out");
    app.add_option("--motor-log", o.motor_logs, "Batch mode: a log of motor states (body yaw)");
    app.add_option("--snapshots-out", o.snapshots_out,
                   "Batch mode: write the stream snapshots here (.jsonl or .siglog)");
    app.add_option("--batch-clock", o.batch_clock,
                   "Batch mode's 'now': arrival (the records' arrival times; late events are "
                   "dropped as live) or capture (the latest capture time: nothing is late)")
        ->capture_default_str();
  };
  program.run = [&](node::NodeContext& ctx) { return run(ctx, o); };
  return node::run_node_main(argc, argv, program);
}

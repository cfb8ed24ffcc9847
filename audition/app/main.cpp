// sig-sound: the Audition module (paper 1 §4.1, paper 2 §3.1) as a daemon or an offline tool.
//
//   sig-sound --input alsa:sig_ears                       live, publishes sound events
//   sig-sound --input sim:config/scenes/x.yaml             live from the simulator (closed loop)
//   sig-sound --input file:x.wav --pace realtime           replays a recording into the system
//   sig-sound --input x.wav --events-out ev.jsonl [--motor-log motor.jsonl]   batch, no network
//
// The algorithm is audition/pipeline; this file only wires a source, the pipeline, the motor
// states and the transport (or the event log).
#include <sndfile.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <mutex>
#include <optional>

#include "sigtrack/audition/audition_pipeline.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/eventlog/motor_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sim/live_audio_source.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/capture_config.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/recorder.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

struct Options {
  std::string input;
  std::string pace;  // empty: fast with --events-out, realtime otherwise
  std::string events_out;
  std::string motor_log;
  std::string separated_dir;
  std::int64_t start_time_ns = -1;  // sim: scene time 0 / a recording's first frame
  // --record-dir: record what the source reads (sources/recorder.hpp)
  std::string record_dir;
};

void write_separated(const fs::path& dir, const audition::AuditionPipeline::SeparatedTrack& t,
                     int sample_rate_hz) {
  fs::create_directories(dir);
  const fs::path path = dir / fmt::format("track-{:06d}-at-{:.3f}s.wav", t.track_id,
                                          static_cast<double>(t.start_time_ns) / 1e9);
  SF_INFO info{};
  info.samplerate = sample_rate_hz;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  if (f == nullptr)
    throw std::runtime_error("cannot write " + path.string() + ": " + sf_strerror(nullptr));
  sf_writef_float(f, t.samples.data(), static_cast<sf_count_t>(t.samples.size()));
  sf_close(f);
}

int run(node::NodeContext& ctx, const Options& o) {
  const auto params = ctx.params();
  const auto audition_cfg = audition::load_audition_config(
      params.section("audition"), ctx.cycle_ms(), fs::path(ctx.common().config_path).parent_path());
  const auto source_section = params.optional_section("source");
  const int sample_rate_hz = audition_cfg.spectrum.stft.sample_rate_hz;
  std::string input = o.input;
  int channels = 2;
  sources::AudioSourceOptions so;
  so.capture.sample_rate_hz = sample_rate_hz;
  if (source_section) {
    if (input.empty()) input = source_section->get("input", "");
    channels = source_section->get_in_range<int>("channels", 2, 2, 4);
    if (const auto cap = source_section->optional_section("capture"))
      so.capture = sources::load_capture_options(*cap, sample_rate_hz);
  }
  ctx.check_params();
  if (input.empty()) {
    ctx.log().error("no input: give --input URI (alsa:DEVICE, file:x.wav, sim:scene.yaml)");
    return 2;
  }
  if (channels != 2 && channels != 4) {
    ctx.log().error("source.channels must be 2 (ears) or 4 (ears + inner body mics), not {}",
                    channels);
    return 2;
  }

  const bool batch = !o.events_out.empty();
  const auto uri = sources::parse_input_uri(input);
  so.pace = o.pace.empty() ? (batch ? sources::Pace::kFast : sources::Pace::kRealtime)
                           : sources::parse_pace(o.pace);
  so.expect_sample_rate_hz = sample_rate_hz;
  so.logger = ctx.logger();
  // ALSA delivers the channels of the channel map: the ears, and the inner mics with 4.
  if (uri.scheme == sources::InputUri::Scheme::kAlsa &&
      static_cast<int>(so.capture.channel_map.size()) != channels) {
    ctx.log().error("source.capture.channel_map has {} entries; source.channels is {}",
                    so.capture.channel_map.size(), channels);
    return 2;
  }
  if (o.start_time_ns >= 0) so.start_time_ns = o.start_time_ns;
  // Batch on the simulator with a motor log replays a closed loop: the log's states turn the
  // rendered body as they did live, in the log's time base (scene time 0 at 0 unless given).
  const bool replay_loop =
      batch && uri.scheme == sources::InputUri::Scheme::kSim && !o.motor_log.empty();
  if (replay_loop && o.start_time_ns < 0) so.start_time_ns = 0;
  // The simulator renders the channels asked for; a recording must have at least the ears.
  if (uri.scheme == sources::InputUri::Scheme::kSim) so.expect_channels = channels;

  // The simulator's live source follows the body yaw from motor states (closed loop).
  auto body_yaw = std::make_shared<sim::BodyYawFeed>();
  sim::register_live_audio_source(body_yaw);

  std::vector<v1::MotorState> motor_log;
  if (!o.motor_log.empty()) {
    motor_log = eventlog::read_motor_states(o.motor_log, "--motor-log: ");
    ctx.log().info("motor log {}: {} motor states", o.motor_log, motor_log.size());
  }

  clock::SteadyClock steady;
  node::NodeRuntime* rt = nullptr;
  if (!batch) {
    rt = &ctx.runtime();
    rt->install_signal_handlers();
    // A read held for --start-time-ns gives up when the node is told to stop.
    so.stop_requested = [rt] { return rt->stop_requested(); };
  }
  clock::Clock& clk = rt != nullptr ? rt->clock() : static_cast<clock::Clock&>(steady);
  auto source = sources::open_audio_source(uri, so, clk);
  source = sources::wrap_node_source(std::move(source), uri, so, clk, o.record_dir, ctx.name());
  const auto format = source->format();
  if (format.channels != channels && !(channels == 2 && format.channels >= 2)) {
    ctx.log().error("{} has {} channel(s); sig-sound needs {} ({})", source->describe(),
                    format.channels, channels == 2 ? "at least 2" : "4",
                    channels == 2
                        ? "left and right ear"
                        : "left ear, right ear, inner left, inner right: source.channels = 4");
    return 2;
  }
  audition::AuditionPipeline pipeline(audition_cfg,
                                      sources::AudioFormat{format.sample_rate_hz, channels});
  pipeline.enable_separation(!o.separated_dir.empty());
  ctx.log().info("input {}; {}", source->describe(), pipeline.describe());

  std::mutex motor_mu;
  std::vector<v1::MotorState> pending_motor;  // from the network
  std::unique_ptr<eventlog::EventLogWriter> writer;
  if (batch) {
    writer = eventlog::open_log_writer(o.events_out);
  } else {
    rt->subscribe("motor", {v1::MOTOR_STATE},
                  [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                    const auto& s = static_cast<const v1::MotorState&>(m);
                    sim::update_from_motor_state(*body_yaw, s);
                    std::lock_guard lock(motor_mu);
                    pending_motor.push_back(s);
                    // The pipeline's frames are in this node's clock.
                    pending_motor.back().mutable_header()->set_capture_time_ns(
                        s.header().local_capture_time_ns());
                  });
    rt->start();
    rt->listen();  // subscribers connect before the first event (node_runtime.hpp)
  }

  std::vector<v1::SoundEvent> events;
  std::size_t next_motor = 0;
  std::size_t next_feed = 0;  // replay_loop: motor states handed to the simulator so far
  clock::Nanos read_end_ns = so.start_time_ns.value_or(0);
  std::uint64_t sequence = 0;
  const auto hop = static_cast<std::size_t>(pipeline.hop_samples());
  double last_progress_s = 0.0;
  double audio_s = 0.0;
  const auto wall_start = steady.now_ns();
  for (;;) {
    if (rt != nullptr && rt->stop_requested()) break;
    if (replay_loop) {
      // What a live source would know when this block's last frame is captured.
      read_end_ns += sources::frame_offset_ns(hop, format.sample_rate_hz);
      while (next_feed < motor_log.size() &&
             motor_log[next_feed].header().capture_time_ns() <= read_end_ns)
        sim::update_from_motor_state(*body_yaw, motor_log[next_feed++]);
    }
    auto block = source->read(hop);
    if (!block) break;
    if (channels == 2 && block->format.channels > 2) {  // keep the ears only
      std::vector<float> ears(block->frames() * 2);
      for (std::size_t i = 0; i < block->frames(); ++i) {
        ears[2 * i] = block->samples[i * static_cast<std::size_t>(block->format.channels)];
        ears[2 * i + 1] = block->samples[i * static_cast<std::size_t>(block->format.channels) + 1];
      }
      block->samples = std::move(ears);
      block->format.channels = 2;
    }
    const auto block_end =
        block->capture_time_ns + sources::frame_offset_ns(block->frames(), format.sample_rate_hz);
    while (next_motor < motor_log.size() &&
           motor_log[next_motor].header().capture_time_ns() <= block_end) {
      pipeline.on_motor_state(motor_log[next_motor]);
      ++next_motor;
    }
    {
      std::lock_guard lock(motor_mu);
      for (const auto& s : pending_motor) pipeline.on_motor_state(s);
      pending_motor.clear();
    }
    events.clear();
    pipeline.process(*block, events);
    for (auto& e : events) {
      const auto capture = e.header().capture_time_ns();
      if (batch) {
        e.mutable_header()->set_node(ctx.name());
        e.mutable_header()->set_sequence(++sequence);
        eventlog::write_event(*writer, capture, e);
      } else {
        rt->publish_event(e, capture);
      }
    }
    if (!o.separated_dir.empty()) {
      for (const auto& t : pipeline.take_separated())
        write_separated(o.separated_dir, t, format.sample_rate_hz);
    }
    audio_s += static_cast<double>(block->frames()) / format.sample_rate_hz;
    if (batch && audio_s - last_progress_s >= 10.0) {
      last_progress_s = audio_s;
      const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
      ctx.log().info("{:.0f} s of audio processed, {} events, {:.0f}x real time", audio_s,
                     pipeline.stats().events, wall_s > 0 ? audio_s / wall_s : 0.0);
    }
  }
  if (!o.separated_dir.empty()) {
    for (const auto& t : pipeline.take_separated(true))
      write_separated(o.separated_dir, t, format.sample_rate_hz);
  }
  const auto& st = pipeline.stats();
  const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
  ctx.log().info(
      "{} after {:.1f} s of audio: {} frames, {} harmonic groups ({} not voiced), {} "
      "sound events ({} of frames held back before the voicing gate), {} frames while the body "
      "turned; {:.0f}x real time",
      rt != nullptr && rt->stop_requested() ? "stopped" : "end of input", audio_s, st.frames,
      st.groups, st.rejected_groups, st.events, st.held_back_events, st.motor_frames,
      wall_s > 0 ? audio_s / wall_s : 0.0);
  if (writer) writer->close();
  if (rt != nullptr) rt->shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-sound";
  program.node = "sound";
  program.summary =
      "sig-sound: sound source localization from harmonic structure (IPD + IID, Dempster-Shafer)";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--input", o.input,
                   "alsa:DEVICE, file:x.wav|x.flac, sim:scene.yaml (default: source.input)");
    app.add_option("--pace", o.pace,
                   "realtime or fast (default: fast with --events-out, else realtime)");
    app.add_option("--events-out", o.events_out,
                   "Batch mode: write sound events here (.jsonl or .siglog), no network");
    app.add_option("--motor-log", o.motor_log,
                   "Batch mode: motor states (.jsonl/.siglog) for motor-noise handling; with a "
                   "sim: input they also turn the rendered body (a closed loop replayed)");
    app.add_option("--separated-dir", o.separated_dir,
                   "Write each separated harmonic stream as a WAV file here");
    app.add_option("--record-dir", o.record_dir,
                   "Record what the node reads here (all channels as WAV + time sidecar)");
    app.add_option("--start-time-ns", o.start_time_ns,
                   "Capture time of the first frame (sim: scene time 0), in the node's clock");
  };
  program.run = [&](node::NodeContext& ctx) { return run(ctx, o); };
  return node::run_node_main(argc, argv, program);
}

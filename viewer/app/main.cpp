// sig-viewer: the Viewer module (paper 1 §3, Fig. 5): the radar chart and the stream chart of
// every stream, sensor event and node in the system.
//
//   sig-viewer                                   live: an X window when DISPLAY is set, else a
//                                                video (output.headless_video)
//   sig-viewer --video run.mp4 --png-dir shots   live, headless outputs (PNG on SIGUSR1 too)
//   sig-viewer --input run.siglog --video out.mp4 [--png-dir frames]
//                                                offline: render a recorded event log, no node
//
// The pictures are drawn by viewer/render from the state viewer/model accumulates; this file
// only wires the events (network or log), the clock and the outputs.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <mutex>
#include <optional>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/viewer/charts.hpp"
#include "sigtrack/viewer/outputs.hpp"
#include "sigtrack/viewer/viewer_config_loader.hpp"
#include "sigtrack/viewer/viewer_model.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

struct Options {
  std::string input;  // offline: an event log
  std::string png_dir;
  double png_every_ms = -1;  // < 0: output.png_every_ms
  std::string video;
  bool no_window = false;
  double duration_s = 0;  // live: stop after this long (0 = until SIGINT/SIGTERM)
};

// SIGUSR1: write a PNG of the current picture (live mode).
std::atomic<bool> g_png_requested{false};
extern "C" void on_sigusr1(int) { g_png_requested.store(true); }

// Writes PNGs at an interval of the picture's time, and on request.
class PngSchedule {
 public:
  PngSchedule(std::optional<viewer::PngWriter>& writer, double every_ms)
      : writer_(writer), every_ns_(static_cast<clock::Nanos>(every_ms * 1e6)) {}
  // True if a PNG is due at `t` (the first call starts the interval).
  bool due(clock::Nanos t) {
    if (!writer_ || every_ns_ <= 0) return false;
    if (!started_) {
      started_ = true;
      next_ns_ = t;
    }
    if (t < next_ns_) return false;
    while (next_ns_ <= t) next_ns_ += every_ns_;
    return true;
  }

 private:
  std::optional<viewer::PngWriter>& writer_;
  clock::Nanos every_ns_;
  bool started_ = false;
  clock::Nanos next_ns_ = 0;
};

struct TimedEvent {
  clock::Nanos time_ns;
  std::unique_ptr<google::protobuf::Message> message;
};

int run_offline(node::NodeContext& ctx, const Options& o, const viewer::ViewerConfig& cfg,
                const viewer::OutputSettings& out) {
  std::string path = o.input;
  if (path.rfind("log:", 0) == 0) path = path.substr(4);
  auto reader = eventlog::open_log_reader(path);
  std::vector<TimedEvent> events;
  std::uint64_t skipped = 0;
  while (auto rec = reader->next()) {
    auto msg = eventlog::parse_event(*rec);
    const auto* header = msg ? wire::header_of(*msg) : nullptr;
    if (header == nullptr) {
      ++skipped;
      continue;
    }
    events.push_back({header->capture_time_ns(), std::move(msg)});
  }
  if (reader->error()) ctx.log().warn("{}: reading stopped: {}", path, reader->error()->message());
  // Logs are in arrival order; the pictures follow capture time.
  std::stable_sort(events.begin(), events.end(),
                   [](const TimedEvent& a, const TimedEvent& b) { return a.time_ns < b.time_ns; });
  if (events.empty()) {
    ctx.log().error("{}: no events to render", path);
    return 1;
  }

  std::optional<viewer::PngWriter> png;
  if (!o.png_dir.empty()) png.emplace(o.png_dir, "frame");
  // Offline, a PNG per time step unless an interval is given.
  const double png_every_ms = o.png_every_ms >= 0 ? o.png_every_ms : 0;
  PngSchedule schedule(png, png_every_ms);
  std::string video_path = o.video;
  if (video_path.empty() && !png) {
    video_path = out.headless_video;
    ctx.log().info("no --video or --png-dir given: writing the video {}", video_path);
  }

  viewer::ViewerModel model(cfg);
  const auto step_ns = static_cast<clock::Nanos>(1e9 / out.video_fps);
  const clock::Nanos t0 = events.front().time_ns;
  const clock::Nanos t_end = events.back().time_ns;
  const auto frames = static_cast<std::uint64_t>((t_end - t0) / step_ns) + 1;
  ctx.log().info("{}: {} events ({} skipped) over {:.1f} s: {} frames at {:g} fps", path,
                 events.size(), skipped, static_cast<double>(t_end - t0) / 1e9, frames,
                 out.video_fps);

  std::unique_ptr<viewer::VideoOutput> video;
  clock::SteadyClock steady;
  const auto wall_start = steady.now_ns();
  std::size_t next = 0;
  double next_progress_s = out.progress_every_s;
  for (std::uint64_t k = 0; k < frames; ++k) {
    const clock::Nanos t = t0 + static_cast<clock::Nanos>(k) * step_ns;
    while (next < events.size() && events[next].time_ns <= t)
      model.on_event(*events[next++].message);
    model.advance_to(t);
    const cv::Mat frame = viewer::render_dashboard(model.state(), cfg);
    if (!video_path.empty()) {
      if (!video) {
        video = std::make_unique<viewer::VideoOutput>(video_path, out.video_fps, frame.size(),
                                                      out.video_fourcc, out.fallback_fourcc);
        if (!video->note().empty()) ctx.log().warn("{}", video->note());
      }
      video->write(frame);
    }
    if (png && (png_every_ms <= 0 || schedule.due(t))) png->write(frame);
    const double log_s = static_cast<double>(t - t0) / 1e9;
    if (log_s >= next_progress_s) {
      next_progress_s += out.progress_every_s;
      const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
      ctx.log().info("{:.0f} / {:.0f} s ({:.0f} %), {} frames, {:.1f}x real time", log_s,
                     static_cast<double>(t_end - t0) / 1e9, 100.0 * (k + 1) / frames, k + 1,
                     wall_s > 0 ? log_s / wall_s : 0.0);
    }
  }
  if (video) video->close();
  const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
  ctx.log().info(
      "rendered {} frames in {:.1f} s{}{}", frames, wall_s,
      video ? fmt::format("; video {} ({}, {} frames)", video->path().string(), video->fourcc(),
                          video->frames())
            : std::string(),
      png ? fmt::format("; {} PNGs in {}", png->written(), png->dir().string()) : std::string());
  return 0;
}

int run_live(node::NodeContext& ctx, const Options& o, const viewer::ViewerConfig& cfg,
             const viewer::OutputSettings& out) {
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  std::signal(SIGUSR1, on_sigusr1);

  std::optional<viewer::ViewerWindow> window;
  if (!o.no_window && viewer::display_available()) window.emplace(out.window_title);
  std::string video_path = o.video;
  if (video_path.empty() && !window) {
    video_path = out.headless_video;
    ctx.log().info("no X display: writing the video {} (--video to choose, --png-dir for PNGs)",
                   video_path);
  }
  std::optional<viewer::PngWriter> png;
  if (!o.png_dir.empty()) png.emplace(o.png_dir, "viewer");
  PngSchedule schedule(png, o.png_every_ms >= 0 ? o.png_every_ms : out.png_every_ms);

  std::mutex mu;
  viewer::ViewerModel model(cfg);
  const auto* me = rt.deployment().find(ctx.name());
  if (me == nullptr)
    throw std::invalid_argument("node '" + ctx.name() + "' is not in the deployment");
  for (const auto& from : me->subscribes) {
    rt.subscribe(from, wire::all_event_types(),
                 [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                   std::lock_guard lock(mu);
                   model.on_event(m);
                 });
  }
  ctx.log().info("subscribed to {}; {}", fmt::join(me->subscribes, ", "),
                 window ? "X window" : "headless");
  rt.start();

  std::unique_ptr<viewer::VideoOutput> video;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / out.redraw_hz));
  const auto start_local = rt.clock().now_ns();
  auto next_tick = start_local;
  std::uint64_t frames = 0;
  cv::Mat frame;
  for (;;) {
    const auto local = rt.clock().now_ns();
    {
      std::lock_guard lock(mu);
      model.advance_to(rt.master_time(local).master_ns);
      frame = viewer::render_dashboard(model.state(), cfg);
    }
    // The viewer's own status reports its drawing time as its cycle time.
    rt.set_cycle_time_ms(static_cast<double>(rt.clock().now_ns() - local) / 1e6);
    ++frames;
    if (window && !window->show(frame)) {
      ctx.log().info("window closed");
      break;
    }
    if (!video_path.empty()) {
      if (!video) {
        video = std::make_unique<viewer::VideoOutput>(video_path, out.redraw_hz, frame.size(),
                                                      out.video_fourcc, out.fallback_fourcc);
        if (!video->note().empty()) ctx.log().warn("{}", video->note());
      }
      video->write(frame);
    }
    if (png && (schedule.due(local) || g_png_requested.exchange(false))) {
      ctx.log().info("wrote {}", png->write(frame).string());
    } else if (!png && g_png_requested.exchange(false)) {
      ctx.log().warn("SIGUSR1: no --png-dir given, no PNG written");
    }
    if (o.duration_s > 0 && static_cast<double>(local - start_local) / 1e9 >= o.duration_s) break;
    next_tick += period.count();
    const auto now = rt.clock().now_ns();
    if (next_tick < now) next_tick = now;  // late (slow draw): skip, keep the steady rate
    if (rt.wait_for_stop(std::chrono::milliseconds((next_tick - now) / 1'000'000))) break;
  }
  if (png && !frame.empty()) ctx.log().info("wrote {}", png->write_as(frame, "final.png").string());
  if (video) {
    video->close();
    ctx.log().info("video {} ({}, {} frames)", video->path().string(), video->fourcc(),
                   video->frames());
  }
  ctx.log().info("stopped after {} frames", frames);
  rt.shutdown();
  return 0;
}

int run(node::NodeContext& ctx, const Options& o) {
  const auto params = ctx.params();
  const auto cfg = viewer::load_viewer_config(params.section("viewer"));
  const auto output = params.optional_section("output");
  const auto out = output ? viewer::load_output_settings(*output) : viewer::OutputSettings{};
  ctx.check_params();
  if (!o.input.empty()) return run_offline(ctx, o, cfg, out);
  return run_live(ctx, o, cfg, out);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-viewer";
  program.node = "viewer";
  program.summary =
      "sig-viewer: radar chart and stream chart of the streams (paper 1 Fig. 5), in an X window, "
      "as PNGs or as a video";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--input", o.input,
                   "Offline: render this event log (.siglog or .jsonl, or log:PATH), no network");
    app.add_option("--png-dir", o.png_dir,
                   "Write PNGs here: offline one per time step (or --png-every), live every "
                   "--png-every ms, on SIGUSR1 and at the end (final.png)");
    app.add_option("--png-every", o.png_every_ms,
                   "Milliseconds between PNGs (default: output.png_every_ms live, every frame "
                   "offline)");
    app.add_option("--video", o.video,
                   "Write a video of the run (.mp4 or .avi; default with no DISPLAY: "
                   "output.headless_video)");
    app.add_flag("--no-window", o.no_window, "Live: no X window even when DISPLAY is set");
    app.add_option("--duration", o.duration_s, "Live: stop after this many seconds");
  };
  program.run = [&](node::NodeContext& ctx) { return run(ctx, o); };
  return node::run_node_main(argc, argv, program);
}

// sig-stereo: the Stereo Vision module (paper 2 §3.4) as a daemon or an offline tool.
//
//   sig-stereo --input pair:l.avi,r.avi --events-out stereo.jsonl     batch, no network
//   sig-stereo --input pair:LEFT_DIR,RIGHT_DIR --pace realtime         replays into the system
//   sig-stereo --input sim:config/scenes/x.yaml                       live from the simulator
//   sig-stereo calibrate --list stereo_calib.xml --out rig.yaml       chessboard calibration
//   sig-stereo calibrate --affine --pair l.png,r.png --out rig.yaml   the paper's affine fallback
//
// The algorithm is stereo/pipeline; this file only wires a source, the calibration, the pipeline,
// the motor states (for the simulator's closed loop) and the transport (or the event log).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sim/live_sources.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/sources/video_recorder.hpp"
#include "sigtrack/stereo/stereo_pipeline.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

struct Options {
  std::string input;
  std::string pace;  // empty: fast with --events-out, realtime otherwise
  std::string events_out;
  std::int64_t start_time_ns = -1;
  // --record-dir: record what the source reads (sources/recorder.hpp)
  std::string record_dir;
  std::uint64_t max_pairs = 0;  // 0 = all
  // calibrate
  CLI::App* calibrate = nullptr;
  std::string out;
  std::string list;
  std::vector<std::string> pairs;
  std::string board;
  double square_size_m = 0.0;
  bool affine = false;
  std::uint64_t every = 1;
};

// A node keeps going over a bad pair or a failed read of a live source, but not for ever.
constexpr int kMaxConsecutiveFailures = 10;

// "9x6" → {9, 6}.
cv::Size parse_board(const std::string& text) {
  const auto x = text.find('x');
  try {
    if (x != std::string::npos) {
      std::size_t a = 0, b = 0;
      const int w = std::stoi(text.substr(0, x), &a);
      const int h = std::stoi(text.substr(x + 1), &b);
      if (a == x && b == text.size() - x - 1 && w >= 2 && h >= 2) return {w, h};
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("--board: expected COLUMNSxROWS of inner corners (e.g. 9x6), got '" +
                              text + "'");
}

// What the `source` section says (read before check_params(), by every command).
struct SourceSettings {
  std::string input;
  double fps = 0.0;  // 0: the recording's own
};

SourceSettings read_source_settings(const config::Section& params) {
  SourceSettings s;
  if (const auto source = params.optional_section("source")) {
    s.input = source->get("input", "");
    s.fps = source->get_in_range<double>("fps", 0.0, 0.0, 10000.0);
  }
  return s;
}

sources::StereoSourceOptions source_options(const SourceSettings& settings, const Options& o,
                                            bool batch) {
  sources::StereoSourceOptions so;
  so.pace = o.pace.empty() ? (batch ? sources::Pace::kFast : sources::Pace::kRealtime)
                           : sources::parse_pace(o.pace);
  if (settings.fps > 0.0) so.fps = settings.fps;
  if (o.start_time_ns >= 0) so.start_time_ns = o.start_time_ns;
  return so;
}

// The rig the pipeline uses: the calibration file, else for sim: the scene's own cameras (the
// simulator renders an ideal rectified rig), else the configured ideal/affine fallback.
stereo::StereoCalibration choose_calibration(node::NodeContext& ctx, const stereo::RigConfig& rig,
                                             const sources::InputUri& uri, cv::Size size) {
  if (!rig.calibration_file.empty()) {
    auto cal = stereo::read_calibration_file(rig.calibration_file);
    ctx.log().info("calibration {}: {}", rig.calibration_file.string(),
                   stereo::model_name(cal.model));
    return cal;
  }
  if (uri.scheme == sources::InputUri::Scheme::kSim) {
    sim::SceneOptions scene_options;
    scene_options.check_files = false;  // only the robot's cameras are read here
    const auto scene = sim::load_scene(uri.target, scene_options);
    ctx.log().info("rig of the scene {}: {:.1f} deg field of view, baseline {:.3f} m", uri.target,
                   scene.robot.camera.hfov_deg, scene.robot.stereo_baseline_m);
    return stereo::ideal_calibration(size, scene.robot.camera.hfov_deg,
                                     scene.robot.stereo_baseline_m);
  }
  auto cal = stereo::fallback_calibration(rig, size);
  ctx.log().info(
      "no calibration file (stereo.rig.calibration_file): the {} rig, {:.1f} deg field "
      "of view, baseline {:.3f} m",
      stereo::model_name(cal.model), rig.hfov_deg, rig.baseline_m);
  return cal;
}

int run_node(node::NodeContext& ctx, const Options& o) {
  const auto params = ctx.params();
  const auto cfg = stereo::load_stereo_config(params.section("stereo"));
  const auto settings = read_source_settings(params);
  const std::string input = o.input.empty() ? settings.input : o.input;
  const bool batch = !o.events_out.empty();
  auto so = source_options(settings, o, batch);
  ctx.check_params();
  if (input.empty()) {
    ctx.log().error(
        "no input: give --input URI (pair:l.avi,r.avi, pair:LEFT_DIR,RIGHT_DIR, sim:scene.yaml)");
    return 2;
  }
  const auto uri = sources::parse_input_uri(input);

  // The simulator's live source follows the body yaw from motor states (closed loop).
  auto body_yaw = std::make_shared<sim::BodyYawFeed>();
  sim::register_live_sources(body_yaw);

  clock::SteadyClock steady;
  node::NodeRuntime* rt = nullptr;
  if (!batch) {
    rt = &ctx.runtime();
    rt->install_signal_handlers();
    // A read held for --start-time-ns gives up when the node is told to stop.
    so.stop_requested = [rt] { return rt->stop_requested(); };
  }
  clock::Clock& clk = rt != nullptr ? rt->clock() : static_cast<clock::Clock&>(steady);
  auto source = sources::open_stereo_source(uri, so, clk);
  source = sources::wrap_node_source(std::move(source), uri, so, clk, o.record_dir, ctx.name());
  stereo::StereoPipeline pipeline(cfg, choose_calibration(ctx, cfg.rig, uri, source->size()));
  if (pipeline.rectifier().image_size() != source->size())
    throw stereo::CalibrationError(fmt::format(
        "{} gives {}x{} images but the calibration {} is for {}x{}", source->describe(),
        source->size().width, source->size().height, cfg.rig.calibration_file.string(),
        pipeline.rectifier().image_size().width, pipeline.rectifier().image_size().height));
  ctx.log().info("input {}; {}", source->describe(), pipeline.describe());

  std::unique_ptr<eventlog::EventLogWriter> writer;
  if (batch) {
    writer = eventlog::open_log_writer(o.events_out);
  } else {
    if (uri.scheme == sources::InputUri::Scheme::kSim) {
      rt->subscribe("motor", {v1::MOTOR_STATE},
                    [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                      sim::update_from_motor_state(*body_yaw,
                                                   static_cast<const v1::MotorState&>(m));
                    });
    }
    rt->start();
    rt->listen();  // subscribers connect before the first event (node_runtime.hpp)
  }

  std::uint64_t sequence = 0;
  int failures = 0;
  double busy_s = 0.0;
  const auto wall_start = steady.now_ns();
  for (;;) {
    if (rt != nullptr && rt->stop_requested()) break;
    if (o.max_pairs > 0 && pipeline.stats().pairs >= o.max_pairs) break;
    std::optional<sources::StereoFramePair> pair;
    try {
      pair = source->read();
    } catch (const sources::SourceError& e) {
      // A recording that cannot be read is the end of a batch run; a node retries a few times.
      if (batch || ++failures >= kMaxConsecutiveFailures) throw;
      ctx.log().error("{} (retrying)", e.what());
      continue;
    }
    if (!pair) break;
    const auto t0 = steady.now_ns();
    v1::StereoFrame frame;
    try {
      frame = pipeline.process(*pair);
    } catch (const std::invalid_argument& e) {
      if (batch || ++failures >= kMaxConsecutiveFailures) throw;
      ctx.log().error("{}: {} (pair skipped)", source->describe(), e.what());
      continue;
    }
    failures = 0;
    const double took_s = static_cast<double>(steady.now_ns() - t0) / 1e9;
    busy_s += took_s;
    const auto capture = pair->capture_time_ns;
    if (batch) {
      frame.mutable_header()->set_node(ctx.name());
      frame.mutable_header()->set_sequence(++sequence);
      eventlog::write_event(*writer, capture, frame);
    } else {
      rt->set_cycle_time_ms(took_s * 1e3);
      rt->publish_event(frame, capture);
    }
    if (ctx.log().should_log(spdlog::level::debug)) {
      for (const auto& ob : frame.objects())
        ctx.log().debug("pair {}: object at {:.2f} m, {:.1f} deg, {:.2f} m wide", pair->index,
                        ob.distance_m(), ob.azimuth_deg(), ob.width_m());
    }
  }
  const auto& st = pipeline.stats();
  const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
  ctx.log().info(
      "end of input: {} pairs, {} objects ({} pairs with any), {:.1f} ms per pair processing, "
      "{:.1f} pairs/s overall",
      st.pairs, st.objects, st.pairs_with_objects,
      st.pairs > 0 ? 1e3 * busy_s / static_cast<double>(st.pairs) : 0.0,
      wall_s > 0 ? static_cast<double>(st.pairs) / wall_s : 0.0);
  if (writer) writer->close();
  if (rt != nullptr) rt->shutdown();
  return 0;
}

// The pairs `calibrate` reads: --list, --pair, or every `every`-th pair of --input.
std::vector<stereo::ImagePair> calibration_pairs(node::NodeContext& ctx, const Options& o,
                                                 const SourceSettings& settings) {
  std::vector<std::pair<fs::path, fs::path>> files;
  if (!o.list.empty()) files = stereo::read_image_list(o.list);
  for (const auto& p : o.pairs) {
    const auto comma = p.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == p.size())
      throw std::invalid_argument("--pair: expected LEFT,RIGHT image files, got '" + p + "'");
    files.emplace_back(p.substr(0, comma), p.substr(comma + 1));
  }
  auto pairs = stereo::load_image_pairs(files);
  if (!o.input.empty()) {
    clock::SteadyClock steady;
    Options fast = o;
    fast.pace = "fast";
    auto source = sources::open_stereo_source(sources::parse_input_uri(o.input),
                                              source_options(settings, fast, true), steady);
    while (auto pair = source->read()) {
      if (pair->index % std::max<std::uint64_t>(o.every, 1) != 0) continue;
      pairs.push_back(stereo::ImagePair{fmt::format("{} pair {}", o.input, pair->index), pair->left,
                                        pair->right});
    }
    ctx.log().info("{}: {} pairs taken", source->describe(), pairs.size() - files.size());
  }
  if (pairs.empty())
    throw std::invalid_argument(
        "calibrate: no image pairs: give --list FILE, --pair L,R or --input");
  return pairs;
}

int run_calibrate(node::NodeContext& ctx, Options o) {
  const auto params = ctx.params();
  auto cfg = stereo::load_stereo_config(params.section("stereo"));
  const auto settings = read_source_settings(params);
  ctx.check_params();
  if (!o.board.empty()) cfg.chessboard.inner_corners = parse_board(o.board);
  if (o.square_size_m > 0.0) cfg.chessboard.square_size_m = o.square_size_m;
  const auto pairs = calibration_pairs(ctx, o, settings);

  stereo::StereoCalibration cal;
  if (o.affine) {
    // The paper's way: an ideal rig (stereo.rig's field of view and baseline) whose right image
    // is warped onto the left's rows.
    cal =
        stereo::ideal_calibration(pairs.front().left.size(), cfg.rig.hfov_deg, cfg.rig.baseline_m);
    const auto a =
        stereo::estimate_affine_alignment(pairs.front().left, pairs.front().right, cfg.affine);
    cal.model = stereo::CalibrationModel::kAffine;
    cal.affine_right = a.affine_right;
    stereo::write_calibration_file(o.out, cal);
    ctx.log().info("affine alignment of {}: {} matches, {} inliers, row RMS {:.3f} px",
                   pairs.front().name, a.matches, a.inliers, a.rms_row_error_px);
    std::cout << "model=affine inliers=" << a.inliers << " rms_row_error_px=" << a.rms_row_error_px
              << " out=" << o.out << std::endl;
    return 0;
  }
  const auto result = stereo::calibrate_chessboard(pairs, cfg.chessboard);
  for (const auto& s : result.skipped) ctx.log().warn("skipped {}", s);
  cal = result.calibration;
  stereo::write_calibration_file(o.out, cal);
  const auto rig = cal.rectified_rig();
  ctx.log().info(
      "stereo calibration from {} of {} pairs ({}x{} board, {} m squares): RMS reprojection error "
      "{:.4f} px (left camera alone {:.4f}, right {:.4f}); rectified f {:.1f} px, baseline {:.4f} "
      "m; wrote {}",
      result.used.size(), pairs.size(), cfg.chessboard.inner_corners.width,
      cfg.chessboard.inner_corners.height, cfg.chessboard.square_size_m, cal.rms_reprojection_px,
      result.rms_left_px, result.rms_right_px, rig.camera().fx_px(), rig.rig.baseline_m(), o.out);
  std::cout << "model=chessboard rms_reprojection_px=" << cal.rms_reprojection_px
            << " pairs_used=" << result.used.size() << " pairs_skipped=" << result.skipped.size()
            << " baseline_m=" << rig.rig.baseline_m() << " out=" << o.out << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-stereo";
  program.node = "stereo";
  program.summary =
      "sig-stereo: people as lengthwise objects in a stereo disparity map (column median, "
      "centre of gravity, triangulation)";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--input", o.input,
                   "pair:l.avi,r.avi, pair:LEFT_DIR,RIGHT_DIR, pair:camera:0,camera:1, "
                   "sbs:camera:0 (one side-by-side camera), sim:scene.yaml (default: "
                   "source.input)");
    app.add_option("--pace", o.pace,
                   "realtime or fast (default: fast with --events-out, else realtime)");
    app.add_option("--events-out", o.events_out,
                   "Batch mode: write stereo frames here (.jsonl or .siglog), no network");
    app.add_option("--record-dir", o.record_dir,
                   "Record what the node reads here (two videos + frame-time sidecars)");
    app.add_option("--start-time-ns", o.start_time_ns,
                   "Capture time of the first pair (sim: scene time 0), in the node's clock");
    app.add_option("--max-pairs", o.max_pairs, "Stop after this many pairs (0: all)");
    o.calibrate = app.add_subcommand(
        "calibrate", "Calibrate the rig from chessboard pairs and write a calibration file");
    o.calibrate->add_option("--out,-o", o.out, "Calibration file to write (YAML)")->required();
    o.calibrate->add_option("--list", o.list,
                            "OpenCV image list (stereo_calib.xml: left, right, left, ...)");
    o.calibrate->add_option("--pair", o.pairs, "LEFT,RIGHT image files (repeatable)");
    o.calibrate->add_option("--board", o.board,
                            "Inner corners COLUMNSxROWS (default stereo.calibration)");
    o.calibrate->add_option("--square-size-m", o.square_size_m,
                            "Board square size in metres (default stereo.calibration)");
    o.calibrate->add_option("--every", o.every, "With --input: every N-th pair");
    o.calibrate->add_flag("--affine", o.affine,
                          "The paper's affine alignment from one textured pair (no board)");
  };
  program.run = [&](node::NodeContext& ctx) {
    return o.calibrate->parsed() ? run_calibrate(ctx, o) : run_node(ctx, o);
  };
  return node::run_node_main(argc, argv, program);
}

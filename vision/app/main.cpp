// sig-face: the Vision module (paper 1 §4.2, paper 2 §3.2) as a daemon, an offline tool and the
// face database's tool.
//
//   sig-face --input camera:0 --db faces.db               live, publishes face events
//   sig-face --input sim:config/scenes/x.yaml --db faces.db  live from the simulator (closed loop)
//   sig-face --input file:x.avi --pace realtime            replays a recording into the system
//   sig-face --db faces.db --input x.avi --events-out faces.jsonl   batch, no network
//   sig-face enroll --name A DIR... [--crops]              enrol from images (or aligned crops)
//   sig-face list | sig-face remove --name A
//
// The algorithm is vision/pipeline; this file only wires a source, the pipeline, the database
// file, the motor states (for the simulator) and the transport (or the event log).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <limits>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sim/live_sources.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/video_recorder.hpp"
#include "sigtrack/sources/video_source.hpp"
#include "sigtrack/vision/face_pipeline.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

// Live cameras are reopened after a failure, waiting this long at first and doubling up to the
// maximum (ours: quick enough for a replugged camera, slow enough not to flood the log).
constexpr std::chrono::milliseconds kReopenFirst{200};
constexpr std::chrono::milliseconds kReopenMax{5000};
// Batch mode reports progress every this many seconds of video.
constexpr double kProgressEvery_s = 10.0;
// The node saves at most one unknown face's crop per this interval (--unknown-dir).
constexpr clock::Nanos kUnknownSaveInterval_ns = 1'000'000'000;

struct Options {
  std::string input;
  std::string pace;  // empty: fast with --events-out, realtime otherwise
  std::string events_out;
  std::string db;
  std::string unknown_dir;
  std::int64_t start_time_ns = -1;
  // --record-dir: record what the source reads (sources/recorder.hpp)
  std::string record_dir;
  // enroll / remove
  std::string name;
  std::vector<std::string> paths;
  bool crops = false;
};

bool is_image_file(const fs::path& p) {
  static const std::vector<std::string> kExt{".png", ".jpg", ".jpeg", ".bmp",  ".pgm",
                                             ".ppm", ".pnm", ".tif",  ".tiff", ".webp"};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(kExt.begin(), kExt.end(), ext) != kExt.end();
}

// "2.png" before "10.png".
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      const auto na = std::stoull(a.substr(i, std::min<std::size_t>(i2 - i, 18)));
      const auto nb = std::stoull(b.substr(j, std::min<std::size_t>(j2 - j, 18)));
      if (na != nb) return na < nb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<fs::path> image_files(const std::vector<std::string>& paths) {
  std::vector<fs::path> out;
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.is_regular_file() && is_image_file(e.path())) in_dir.push_back(e.path());
      }
      std::sort(in_dir.begin(), in_dir.end(), [](const fs::path& a, const fs::path& b) {
        return natural_less(a.filename().string(), b.filename().string());
      });
      if (in_dir.empty()) throw std::runtime_error("no image files in the folder " + p);
      out.insert(out.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(p, ec)) {
      out.emplace_back(p);
    } else {
      throw std::runtime_error("no such file or folder: " + p);
    }
  }
  return out;
}

std::string require_db(const Options& o, const vision::VisionConfig& cfg) {
  if (!o.db.empty()) return o.db;
  if (cfg.database.path) return cfg.database.path->string();
  throw std::invalid_argument("no face database: give --db PATH (or set face.database.path)");
}

vision::FaceDatabase load_or_new(const fs::path& path, const vision::VisionConfig& cfg) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return vision::empty_database(cfg.identification.crop);
  return vision::load_face_database(path);
}

int run_enroll(node::NodeContext& ctx, const Options& o, const vision::VisionConfig& cfg) {
  vision::check_person_name(o.name);
  const fs::path path = require_db(o, cfg);
  if (o.paths.empty()) throw std::invalid_argument("enroll: give the images (files or folders)");
  const auto files = image_files(o.paths);
  std::unique_ptr<vision::FaceDetector> detector;
  if (!o.crops) detector = vision::make_face_detector(cfg.detection);
  const vision::FaceDatabaseLock lock(path);
  auto db = load_or_new(path, cfg);
  vision::check_database_crops(db, cfg.identification.crop);
  const auto& crop_cfg = cfg.identification.crop;
  std::size_t added = 0;
  std::vector<std::string> skipped;
  for (const auto& f : files) {
    if (o.crops) {
      cv::Mat crop = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
      if (crop.empty()) throw std::runtime_error("cannot read the image " + f.string());
      if (crop.cols != crop_cfg.width_px || crop.rows != crop_cfg.height_px) {
        throw std::runtime_error(fmt::format(
            "{} is {}x{}; --crops takes aligned crops of {}x{} (as sig-face --unknown-dir saves)",
            f.string(), crop.cols, crop.rows, crop_cfg.width_px, crop_cfg.height_px));
      }
      db.add(o.name, crop);
      ++added;
      continue;
    }
    const cv::Mat image = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (image.empty()) {
      ctx.log().warn("cannot read the image {}: skipped", f.string());
      skipped.push_back(f.filename().string());
      continue;
    }
    const auto crop = vision::still_face_crop(image, *detector, cfg);
    if (!crop) {
      ctx.log().warn("no face found in {}: skipped", f.string());
      skipped.push_back(f.filename().string());
      continue;
    }
    db.add(o.name, *crop);
    ++added;
  }
  if (added == 0) {
    throw std::runtime_error("enroll: no face in any of the " + std::to_string(files.size()) +
                             " images; nothing was enrolled");
  }
  vision::save_next_revision(db, path);
  const auto* person = db.find(o.name);
  ctx.log().info("enrolled {} crops of '{}' ({} in all){}; {} now holds {} people (revision {})",
                 added, o.name, person->crops.size(),
                 skipped.empty() ? "" : fmt::format(", {} images skipped", skipped.size()),
                 path.string(), db.people.size(), db.revision);
  return 0;
}

int run_list(const Options& o, const vision::VisionConfig& cfg) {
  const fs::path path = require_db(o, cfg);
  const auto db = vision::load_face_database(path);
  fmt::print("{}: revision {}, {} people, {} crops ({}x{}, {})\n", path.string(), db.revision,
             db.people.size(), db.crops(), db.crop_width_px, db.crop_height_px,
             db.crop_description);
  for (const auto& p : db.people) fmt::print("{}\t{}\n", p.name, p.crops.size());
  return 0;
}

int run_remove(node::NodeContext& ctx, const Options& o, const vision::VisionConfig& cfg) {
  const fs::path path = require_db(o, cfg);
  const vision::FaceDatabaseLock lock(path);
  auto db = vision::load_face_database(path);
  if (!db.remove(o.name)) {
    ctx.log().error("{} holds nobody called '{}'", path.string(), o.name);
    return 1;
  }
  vision::save_next_revision(db, path);
  ctx.log().info("removed '{}'; {} now holds {} people (revision {})", o.name, path.string(),
                 db.people.size(), db.revision);
  return 0;
}

bool is_live_camera(const sources::InputUri& uri) {
  return uri.scheme == sources::InputUri::Scheme::kCamera ||
         uri.scheme == sources::InputUri::Scheme::kV4l2;
}

// Keeps the pipeline's people in step with the database file (enrolment while running).
class DatabaseWatcher {
 public:
  DatabaseWatcher(std::optional<fs::path> path, std::shared_ptr<spdlog::logger> log)
      : path_(std::move(path)), log_(std::move(log)) {}

  // Loads the file when it changed since the last look. `required`: errors are thrown (batch
  // mode, start-up), otherwise logged and the previous people kept.
  void poll(vision::FacePipeline& pipeline, bool required) {
    if (!path_) return;
    const auto stamp = vision::file_stamp(*path_);
    if (stamp == stamp_ && looked_) return;
    looked_ = true;
    stamp_ = stamp;
    if (!stamp) {
      const std::string msg = "face database " + path_->string() +
                              " does not exist: every face is unknown until people are enrolled "
                              "(sig-face enroll --db " +
                              path_->string() + " --name NAME DIR)";
      if (required) throw vision::FaceDatabaseError(msg);
      log_->warn("{}", msg);
      return;
    }
    try {
      const auto db = vision::load_face_database(*path_);
      if (db.revision == revision_ && have_revision_) return;
      const auto learnt = pipeline.use_database(db);
      log_->info("face database {} revision {}: {} people, {} crops learnt{}", path_->string(),
                 db.revision, db.people.size(), learnt, have_revision_ ? " online" : "");
      revision_ = db.revision;
      have_revision_ = true;
    } catch (const std::exception& e) {
      if (required) throw;
      log_->error("{} (keeping the {} people known before)", e.what(),
                  pipeline.identifier().registered_faces());
    }
  }

 private:
  std::optional<fs::path> path_;
  std::shared_ptr<spdlog::logger> log_;
  std::optional<vision::FileStamp> stamp_;
  bool looked_ = false;
  std::uint64_t revision_ = 0;
  bool have_revision_ = false;
};

int run_tracker(node::NodeContext& ctx, const Options& o, const vision::VisionConfig& cfg) {
  if (o.input.empty()) {
    ctx.log().error(
        "no input: give --input URI (camera:N, v4l2:/dev/videoN, file:x.avi, "
        "images:DIR, sim:scene.yaml)");
    return 2;
  }
  const bool batch = !o.events_out.empty();
  const auto uri = sources::parse_input_uri(o.input);
  sources::VideoSourceOptions so;
  so.pace = o.pace.empty() ? (batch ? sources::Pace::kFast : sources::Pace::kRealtime)
                           : sources::parse_pace(o.pace);
  if (uri.scheme == sources::InputUri::Scheme::kImages) so.fps = cfg.frame_rate_hz;
  vision::apply_capture_config(cfg.capture, uri.scheme, so);
  if (o.start_time_ns >= 0) {
    so.start_time_ns = o.start_time_ns;
  } else if (batch && uri.scheme == sources::InputUri::Scheme::kSim) {
    so.start_time_ns = 0;  // offline, time starts at the scene's 0 (DESIGN.md, "Time")
  }

  // The simulator's live source follows the body yaw from motor states (closed loop).
  auto body_yaw = std::make_shared<sim::BodyYawFeed>();
  sim::register_live_sources(body_yaw);

  std::optional<vision::CameraIntrinsics> intrinsics;
  if (cfg.localization.intrinsics_file) {
    intrinsics = vision::read_intrinsics_file(*cfg.localization.intrinsics_file);
  }
  vision::FacePipeline pipeline(cfg, vision::make_face_detector(cfg.detection), intrinsics);
  std::optional<fs::path> db_path;
  if (!o.db.empty()) {
    db_path = o.db;
  } else if (cfg.database.path) {
    db_path = cfg.database.path;
  }
  DatabaseWatcher watcher(db_path, ctx.logger());
  watcher.poll(pipeline, batch);
  if (!db_path) ctx.log().warn("no face database (--db): every face is reported unknown");
  if (!o.unknown_dir.empty()) fs::create_directories(o.unknown_dir);

  clock::SteadyClock steady;
  node::NodeRuntime* rt = nullptr;
  if (!batch) {
    rt = &ctx.runtime();
    rt->install_signal_handlers();
    // A read held for --start-time-ns gives up when the node is told to stop.
    so.stop_requested = [rt] { return rt->stop_requested(); };
  }
  clock::Clock& clk = rt != nullptr ? rt->clock() : static_cast<clock::Clock&>(steady);
  std::unique_ptr<eventlog::EventLogWriter> writer;
  if (batch) {
    writer = eventlog::open_log_writer(o.events_out);
  } else {
    rt->subscribe("motor", {v1::MOTOR_STATE},
                  [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                    sim::update_from_motor_state(*body_yaw, static_cast<const v1::MotorState&>(m));
                  });
    rt->start();
    rt->listen();  // subscribers connect before the first event (node_runtime.hpp)
  }
  const auto stopping = [&] { return rt != nullptr && rt->stop_requested(); };

  // Opens the source; a live camera in node mode is retried with back-off until it opens.
  std::chrono::milliseconds backoff = kReopenFirst;
  const auto open_source = [&]() -> std::unique_ptr<sources::VideoSource> {
    for (;;) {
      try {
        auto s = sources::wrap_node_source(sources::open_video_source(uri, so, clk), uri, so, clk,
                                           o.record_dir, ctx.name());
        ctx.log().info("input {}; detector {}", s->describe(), pipeline.detector().describe());
        backoff = kReopenFirst;
        return s;
      } catch (const sources::SourceError& e) {
        if (batch || !is_live_camera(uri)) throw;
        ctx.log().error("{}; retrying in {} ms", e.what(), backoff.count());
      }
      if (rt->wait_for_stop(backoff)) return nullptr;
      backoff = std::min(backoff * 2, kReopenMax);
    }
  };
  auto source = open_source();

  const double cycle_ms = ctx.cycle_ms();
  const auto cycle_ns = static_cast<clock::Nanos>(cycle_ms * 1e6);
  std::optional<clock::Nanos> next_due;
  std::uint64_t sequence = 0;
  double video_s = 0.0, last_progress_s = 0.0;
  std::optional<clock::Nanos> last_unknown_save;
  auto last_poll = steady.now_ns();
  const auto poll_ns = static_cast<clock::Nanos>(cfg.database.poll_interval_ms * 1e6);
  std::optional<clock::Nanos> first_capture;
  const auto wall_start = steady.now_ns();
  while (source && !stopping()) {
    std::optional<sources::VideoFrame> frame;
    try {
      frame = source->read();
    } catch (const sources::SourceError& e) {
      if (batch || !is_live_camera(uri)) throw;
      ctx.log().error("{}; reopening the camera", e.what());
      source.reset();
      if (rt->wait_for_stop(backoff)) break;
      source = open_source();
      continue;
    }
    if (!frame) break;
    if (!first_capture) first_capture = frame->capture_time_ns;
    const double period_ns = source->fps() > 0 ? 1e9 / source->fps() : 0.0;
    video_s = static_cast<double>(frame->capture_time_ns - *first_capture) / 1e9;
    if (!batch && steady.now_ns() - last_poll >= poll_ns) {
      last_poll = steady.now_ns();
      watcher.poll(pipeline, false);
    }
    // One event per cycle (paper 2, Table 2: 150 ms): the frame nearest each due time.
    if (next_due && cycle_ns > 0 &&
        static_cast<double>(frame->capture_time_ns) + period_ns / 2 <
            static_cast<double>(*next_due)) {
      continue;
    }
    next_due = next_due ? *next_due + cycle_ns : frame->capture_time_ns + cycle_ns;
    if (cycle_ns > 0 && *next_due <= frame->capture_time_ns)
      next_due = frame->capture_time_ns + cycle_ns;

    const auto t0 = steady.now_ns();
    v1::FaceFrame ev = pipeline.process(frame->image, frame->capture_time_ns, frame->index);
    const double processing_ms = static_cast<double>(steady.now_ns() - t0) / 1e6;
    ev.set_processing_ms(processing_ms);
    if (!o.unknown_dir.empty()) {
      for (std::size_t i = 0; i < pipeline.last_faces().size(); ++i) {
        const auto& f = pipeline.last_faces()[i];
        if (!f.identification.unknown || f.crop.empty()) continue;
        if (last_unknown_save &&
            frame->capture_time_ns - *last_unknown_save < kUnknownSaveInterval_ns) {
          break;
        }
        last_unknown_save = frame->capture_time_ns;
        cv::imwrite(
            (fs::path(o.unknown_dir) / fmt::format("unknown-{:08d}-{}.png", frame->index, i))
                .string(),
            f.crop);
      }
    }
    if (batch) {
      ev.mutable_header()->set_node(ctx.name());
      ev.mutable_header()->set_sequence(++sequence);
      eventlog::write_event(*writer, frame->capture_time_ns, ev);
    } else {
      rt->set_cycle_time_ms(processing_ms);
      rt->publish_event(ev, frame->capture_time_ns);
    }
    if (batch && video_s - last_progress_s >= kProgressEvery_s) {
      last_progress_s = video_s;
      const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
      ctx.log().info("{:.0f} s of video, {} frames processed, {} faces, {:.1f}x real time", video_s,
                     pipeline.stats().frames, pipeline.stats().faces,
                     wall_s > 0 ? video_s / wall_s : 0.0);
    }
  }
  const auto& st = pipeline.stats();
  const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
  ctx.log().info(
      "end of input after {:.1f} s of video: {} frames processed ({:.1f} per s of wall time), {} "
      "faces ({} unknown), {} boxes discarded",
      video_s, st.frames, wall_s > 0 ? static_cast<double>(st.frames) / wall_s : 0.0, st.faces,
      st.unknown_faces, st.discarded_boxes);
  if (writer) writer->close();
  if (rt != nullptr) rt->shutdown();
  return 0;
}

enum class Command { kTrack, kEnroll, kList, kRemove };

}  // namespace

int main(int argc, char** argv) {
  Options o;
  Command command = Command::kTrack;
  CLI::App* enroll = nullptr;
  CLI::App* list = nullptr;
  CLI::App* remove = nullptr;
  node::NodeProgram program;
  program.program = "sig-face";
  program.node = "face";
  program.summary =
      "sig-face: multiple face detection, localization and identification (Online LDA)";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--input", o.input,
                   "camera:N, v4l2:/dev/videoN, file:x.avi, images:DIR, sim:scene.yaml");
    app.add_option("--pace", o.pace,
                   "realtime or fast (default: fast with --events-out, else realtime)");
    app.add_option("--events-out", o.events_out,
                   "Batch mode: write face events here (.jsonl or .siglog), no network");
    app.add_option("--db", o.db, "The face database (default: face.database.path)");
    app.add_option("--unknown-dir", o.unknown_dir,
                   "Save crops of unknown faces here (at most one a second), for "
                   "`sig-face enroll --crops`");
    app.add_option("--record-dir", o.record_dir,
                   "Record what the node reads into this folder (video + frame-time sidecar)");
    app.add_option("--start-time-ns", o.start_time_ns,
                   "Capture time of the first frame (sim: scene time 0), in the node's clock");
    enroll = app.add_subcommand("enroll", "Enrol a person from images of their face");
    enroll->add_option("--name", o.name, "The person's name")->required();
    enroll->add_option("paths", o.paths, "Image files or folders")->required();
    enroll->add_flag("--crops", o.crops,
                     "The images are aligned crops already (from --unknown-dir)");
    list = app.add_subcommand("list", "List the enrolled people");
    remove = app.add_subcommand("remove", "Remove an enrolled person");
    remove->add_option("--name", o.name, "The person's name")->required();
  };
  program.run = [&](node::NodeContext& ctx) {
    if (enroll->parsed()) command = Command::kEnroll;
    if (list->parsed()) command = Command::kList;
    if (remove->parsed()) command = Command::kRemove;
    const auto face = ctx.params().section("face");
    const auto cfg = vision::load_vision_config(face, sim::default_data_dir());
    ctx.check_params();
    cv::setNumThreads(cfg.opencv_threads);
    switch (command) {
      case Command::kEnroll:
        return run_enroll(ctx, o, cfg);
      case Command::kList:
        return run_list(o, cfg);
      case Command::kRemove:
        return run_remove(ctx, o, cfg);
      case Command::kTrack:
        break;
    }
    return run_tracker(ctx, o, cfg);
  };
  return node::run_node_main(argc, argv, program);
}

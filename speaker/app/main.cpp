// sig-speaker: the Speaker module (paper 2 §3.3) as a daemon, an offline tool and the tool that
// makes its speaker database.
//
//   sig-speaker --db speakers.db --input alsa:sigtrack_mics      live, publishes speaker events
//   sig-speaker --db speakers.db --input sim:config/scenes/x.yaml  live from the simulator
//   sig-speaker --db speakers.db --input x.wav --events-out speakers.jsonl   batch, no network
//   sig-speaker --db speakers.db train-ubm [--max-seconds S] [--exclude F...] FILES|FOLDERS...
//                                                                           background model
//   sig-speaker --db speakers.db enroll --name X [--max-seconds S] [--exclude F...] [--replace]
//               FILES|FOLDERS...
//   sig-speaker --db speakers.db list
//   sig-speaker --db speakers.db remove --name X
//
// The algorithm is speaker/pipeline; this file only wires a source, the pipeline, the motor
// states (for the simulator's closed loop) and the transport (or the event log), and reads
// audio files for the database commands.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sim/live_audio_source.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/capture_config.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/recorder.hpp"
#include "sigtrack/speaker/enrolment.hpp"
#include "sigtrack/speaker/identifier.hpp"
#include "sigtrack/speaker/speaker_config.hpp"
#include "sigtrack/speaker/speaker_database.hpp"
#include "sigtrack/speaker/speaker_pipeline.hpp"
#include "sigtrack/speaker/speech_features.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

struct Options {
  std::string input;
  std::string pace;  // empty: fast with --events-out, realtime otherwise
  std::string events_out;
  std::string db;
  std::int64_t start_time_ns = -1;
  // --record-dir: record what the source reads (sources/recorder.hpp)
  std::string record_dir;
  // Subcommands.
  CLI::App* enroll = nullptr;
  CLI::App* train_ubm = nullptr;
  CLI::App* list = nullptr;
  CLI::App* remove = nullptr;
  std::string speaker_name;
  std::vector<std::string> files;
  double max_seconds = 0.0;
  std::vector<std::string> exclude;  // files never read (e.g. a test scene's own recordings)
  bool replace = false;
};

// The audio files of the arguments: a file as it is, a folder's files (recursively, in byte
// order of their path relative to the folder: the enrolment rule of sim/README.md).
std::vector<fs::path> audio_files(const std::string& arg) {
  const fs::path p(arg);
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return {p};
  if (!fs::is_directory(p, ec)) throw std::invalid_argument(arg + ": no such file or folder");
  std::vector<std::string> rel;
  for (const auto& e : fs::recursive_directory_iterator(p)) {
    if (!e.is_regular_file()) continue;
    auto ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".wav" || ext == ".flac" || ext == ".ogg" || ext == ".aiff" || ext == ".au")
      rel.push_back(fs::relative(e.path(), p).string());
  }
  std::sort(rel.begin(), rel.end());
  if (rel.empty()) throw std::invalid_argument(arg + ": no audio files (.wav, .flac, ...) in it");
  std::vector<fs::path> out;
  for (const auto& r : rel) out.push_back(p / r);
  return out;
}

struct MonoRecording {
  std::vector<float> samples;
  int sample_rate_hz = 0;
};

// A recording through the same file source the nodes use (common/sources), ears averaged.
MonoRecording read_mono(const fs::path& path) {
  clock::SteadyClock steady;
  sources::AudioSourceOptions so;
  so.pace = sources::Pace::kFast;
  auto src =
      sources::open_audio_source(sources::parse_input_uri("file:" + path.string()), so, steady);
  MonoRecording r;
  r.sample_rate_hz = src->format().sample_rate_hz;
  const auto ch = static_cast<std::size_t>(src->format().channels);
  while (auto b = src->read(65536)) {
    for (std::size_t i = 0; i < b->frames(); ++i) {
      const float* f = b->samples.data() + i * ch;
      r.samples.push_back(ch >= 2 ? 0.5F * (f[0] + f[1]) : f[0]);
    }
  }
  return r;
}

// Features of every recording of the arguments (each argument limited to the files that start
// in its first max_seconds, when > 0), leaving out the excluded files before the seconds are
// counted: the held-out material of a scene stays out of its models whatever its place.
struct Material {
  std::vector<speaker::FeatureMatrix> recordings;
  std::vector<std::string> sources;
  std::size_t files = 0;
  double audio_s = 0.0;
  double voiced_s = 0.0;
};

Material read_material(const std::vector<std::string>& args, double max_seconds,
                       const std::vector<std::string>& exclude, const speaker::SpeakerConfig& cfg,
                       spdlog::logger& log) {
  std::set<fs::path> excluded;
  for (const auto& e : exclude) {
    std::error_code ec;
    const auto c = fs::weakly_canonical(e, ec);
    excluded.insert(ec ? fs::path(e) : c);
  }
  std::uint64_t seed = 0;
  Material m;
  for (const auto& arg : args) {
    double arg_s = 0.0;
    std::size_t used = 0, skipped = 0;
    // Clean and (enrolment.augmentation) in simulated rooms, each normalised as one stream.
    speaker::TrainingMaterial material(cfg.features, cfg.enrolment.augmentation, ++seed);
    for (const auto& f : audio_files(arg)) {
      if (max_seconds > 0.0 && arg_s >= max_seconds) break;
      std::error_code ec;
      if (excluded.count(fs::weakly_canonical(f, ec)) > 0) {
        ++skipped;
        continue;
      }
      const auto rec = read_mono(f);
      const double dur = static_cast<double>(rec.samples.size()) / rec.sample_rate_hz;
      arg_s += dur;
      material.add(rec.samples, rec.sample_rate_hz);
      m.audio_s += dur;
      ++used;
      ++m.files;
    }
    m.voiced_s += material.voiced_s();
    for (auto& r : material.take()) m.recordings.push_back(std::move(r));
    m.sources.push_back(arg);
    if (skipped > 0)
      log.info("{}: {} files, {:.1f} s of audio ({} excluded files left out)", arg, used, arg_s,
               skipped);
    else
      log.info("{}: {} files, {:.1f} s of audio", arg, used, arg_s);
  }
  log.info("{:.1f} s of audio, {:.1f} s of it voiced", m.audio_s, m.voiced_s);
  return m;
}

std::string local_time(std::int64_t unix_s) {
  if (unix_s <= 0) return "-";
  const std::time_t t = unix_s;
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::int64_t now_unix_s() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

speaker::SpeakerDatabase read_or_new(const fs::path& path, const speaker::SpeakerConfig& cfg) {
  if (fs::exists(path)) return speaker::read_database(path);
  speaker::SpeakerDatabase db;
  db.feature_signature = speaker::feature_signature(cfg.features);
  return db;
}

void check_features(const speaker::SpeakerDatabase& db, const fs::path& path,
                    const speaker::SpeakerConfig& cfg) {
  const auto want = speaker::feature_signature(cfg.features);
  if (db.feature_signature != want)
    throw speaker::DatabaseError(path.string() + " was made with features '" +
                                 db.feature_signature + "'; the config has '" + want + "'");
}

int cmd_train_ubm(node::NodeContext& ctx, const Options& o, const speaker::SpeakerConfig& cfg) {
  const fs::path path = o.db;
  auto db = read_or_new(path, cfg);
  if (!db.speakers.empty())
    throw speaker::DatabaseError(
        path.string() + " has " + std::to_string(db.speakers.size()) +
        " enrolled speakers, adapted from its background model; a new background model would "
        "invalidate them: remove them first, or start a new database");
  db.feature_signature = speaker::feature_signature(cfg.features);
  const auto m = read_material(o.files, o.max_seconds, o.exclude, cfg, ctx.log());
  speaker::EmReport report;
  const auto start = std::chrono::steady_clock::now();
  db.ubm = speaker::train_background_model(m.recordings, cfg.background,
                                           cfg.features.mfcc.hop_ms / 1000.0, &report);
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  db.ubm_speech_s = m.voiced_s;
  db.ubm_recordings = static_cast<std::uint32_t>(m.files);
  db.ubm_trained_unix_s = now_unix_s();
  speaker::write_database(path, db);
  ctx.log().info(
      "{}: background model of {} Gaussians x {} trained in {} EM iterations ({:.1f} s), "
      "mean frame log-likelihood {:.2f}",
      path.string(), db.ubm->components(), db.ubm->dims(), report.iterations, took_s,
      report.log_likelihoods.empty() ? 0.0 : report.log_likelihoods.back());
  return 0;
}

int cmd_enroll(node::NodeContext& ctx, const Options& o, const speaker::SpeakerConfig& cfg) {
  const fs::path path = o.db;
  if (!fs::exists(path))
    throw speaker::DatabaseError(path.string() +
                                 ": no such database; make one with `sig-speaker --db " +
                                 path.string() + " train-ubm FILES...` first");
  auto db = speaker::read_database(path);
  check_features(db, path, cfg);
  if (!db.ubm)
    throw speaker::DatabaseError(path.string() +
                                 " has no background model: run `sig-speaker --db " +
                                 path.string() + " train-ubm FILES...` first");
  if (o.speaker_name == speaker::kUnknownSpeaker)
    throw std::invalid_argument(
        "'unknown' is what sig-speaker says for nobody enrolled; choose "
        "another name");
  if (db.find(o.speaker_name) != nullptr && !o.replace)
    throw speaker::DatabaseError(path.string() + " already has '" + o.speaker_name +
                                 "' (add --replace to enrol again)");
  const auto m = read_material(o.files, o.max_seconds, o.exclude, cfg, ctx.log());
  auto s = speaker::enrol_speaker(o.speaker_name, *db.ubm, m.recordings, cfg.enrolment,
                                  cfg.features.mfcc.hop_ms / 1000.0, m.voiced_s);
  s.enrolled_unix_s = now_unix_s();
  s.sources = m.sources;
  const bool replaced = db.put(std::move(s));
  speaker::write_database(path, db);
  ctx.log().info("{}: {} '{}' ({:.1f} s of speech); {} speaker(s)", path.string(),
                 replaced ? "re-enrolled" : "enrolled", o.speaker_name, m.voiced_s,
                 db.speakers.size());
  return 0;
}

int cmd_list(const Options& o) {
  const fs::path path = o.db;
  const auto db = speaker::read_database(path);
  std::cout << path.string() << ": format " << speaker::kDatabaseFormatVersion << ", features '"
            << db.feature_signature << "'\n";
  if (db.ubm)
    std::cout << fmt::format(
        "background model: {} Gaussians x {} coefficients, {:.1f} s of speech from {} "
        "recordings, trained {}\n",
        db.ubm->components(), db.ubm->dims(), db.ubm_speech_s, db.ubm_recordings,
        local_time(db.ubm_trained_unix_s));
  else
    std::cout << "background model: none (sig-speaker train-ubm)\n";
  std::cout << db.speakers.size() << (db.speakers.size() == 1 ? " speaker" : " speakers")
            << (db.speakers.empty() ? "\n" : ":\n");
  for (const auto& s : db.speakers)
    std::cout << fmt::format("  {}\t{:.1f} s of speech, enrolled {}\n", s.name, s.speech_s,
                             local_time(s.enrolled_unix_s));
  return 0;
}

int cmd_remove(node::NodeContext& ctx, const Options& o) {
  const fs::path path = o.db;
  auto db = speaker::read_database(path);
  if (!db.remove(o.speaker_name))
    throw speaker::DatabaseError(path.string() + " has no speaker '" + o.speaker_name + "'");
  speaker::write_database(path, db);
  ctx.log().info("{}: removed '{}'; {} speakers", path.string(), o.speaker_name,
                 db.speakers.size());
  return 0;
}

int run(node::NodeContext& ctx, const Options& o) {
  const auto params = ctx.params();
  const auto cfg = speaker::load_speaker_config(params.section("speaker"), ctx.cycle_ms());
  const auto source_section = params.optional_section("source");
  std::string input = o.input;
  sources::AudioSourceOptions so;
  so.capture.sample_rate_hz = cfg.sample_rate_hz;
  if (source_section) {
    if (input.empty()) input = source_section->get("input", "");
    if (const auto cap = source_section->optional_section("capture"))
      so.capture = sources::load_capture_options(*cap, cfg.sample_rate_hz);
  }
  ctx.check_params();
  if (o.db.empty()) {
    ctx.log().error("no speaker database: give --db PATH");
    return 2;
  }
  if (o.train_ubm->parsed()) return cmd_train_ubm(ctx, o, cfg);
  if (o.enroll->parsed()) return cmd_enroll(ctx, o, cfg);
  if (o.list->parsed()) return cmd_list(o);
  if (o.remove->parsed()) return cmd_remove(ctx, o);

  if (input.empty()) {
    ctx.log().error("no input: give --input URI (alsa:DEVICE, file:x.wav, sim:scene.yaml)");
    return 2;
  }
  const auto db = speaker::read_database(o.db);
  if (db.speakers.empty())
    ctx.log().warn("{} has no enrolled speakers: every decision will be 'unknown'", o.db);

  const bool batch = !o.events_out.empty();
  const auto uri = sources::parse_input_uri(input);
  so.pace = o.pace.empty() ? (batch ? sources::Pace::kFast : sources::Pace::kRealtime)
                           : sources::parse_pace(o.pace);
  so.logger = ctx.logger();
  if (o.start_time_ns >= 0) so.start_time_ns = o.start_time_ns;
  // The simulator renders the ears at the microphones' rate; recordings of any rate and channel
  // count are taken as they are (resampled, ears averaged).
  if (uri.scheme == sources::InputUri::Scheme::kSim) {
    so.expect_channels = 2;
    so.expect_sample_rate_hz = cfg.sample_rate_hz;
  }
  auto body_yaw = std::make_shared<sim::BodyYawFeed>();
  sim::register_live_audio_source(body_yaw);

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
  speaker::SpeakerPipeline pipeline(cfg, db, format);
  ctx.log().info("input {}; {}", source->describe(), pipeline.describe());

  std::unique_ptr<eventlog::EventLogWriter> writer;
  if (batch) {
    writer = eventlog::open_log_writer(o.events_out);
  } else {
    // The simulator's live source follows the body yaw from motor states (closed loop).
    rt->subscribe("motor", {v1::MOTOR_STATE},
                  [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                    sim::update_from_motor_state(*body_yaw, static_cast<const v1::MotorState&>(m));
                  });
    rt->start();
    rt->listen();  // subscribers connect before the first event (node_runtime.hpp)
  }

  std::uint64_t sequence = 0;
  auto emit = [&](std::vector<v1::SpeakerEvent>& events) {
    for (auto& e : events) {
      const auto capture = e.header().capture_time_ns();
      if (batch) {
        e.mutable_header()->set_node(ctx.name());
        e.mutable_header()->set_sequence(++sequence);
        eventlog::write_event(*writer, capture, e);
      } else {
        // The span is in the source's (local) time base too: into the master's.
        e.set_span_start_time_ns(rt->master_time(e.span_start_time_ns()).master_ns);
        e.set_span_end_time_ns(rt->master_time(e.span_end_time_ns()).master_ns);
        rt->publish_event(e, capture);
      }
    }
    events.clear();
  };

  std::vector<v1::SpeakerEvent> events;
  const auto block_frames = static_cast<std::size_t>(std::max(1, format.sample_rate_hz / 50));
  double audio_s = 0.0;
  double last_progress_s = 0.0;
  const auto wall_start = steady.now_ns();
  for (;;) {
    if (rt != nullptr && rt->stop_requested()) break;
    auto block = source->read(block_frames);
    if (!block) break;
    pipeline.process(*block, events);
    emit(events);
    audio_s += static_cast<double>(block->frames()) / format.sample_rate_hz;
    if (batch && audio_s - last_progress_s >= 60.0) {
      last_progress_s = audio_s;
      const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
      ctx.log().info("{:.0f} s of audio processed, {} events, {:.0f}x real time", audio_s,
                     pipeline.stats().events, wall_s > 0 ? audio_s / wall_s : 0.0);
    }
  }
  pipeline.finish(events);
  emit(events);
  const auto& st = pipeline.stats();
  const double wall_s = static_cast<double>(steady.now_ns() - wall_start) / 1e9;
  ctx.log().info(
      "end of input after {:.1f} s of audio: {:.1f} s voiced, {} speaker events ({} unknown), {} "
      "gaps; {:.0f}x real time",
      audio_s, static_cast<double>(st.voiced_frames) * cfg.features.mfcc.hop_ms / 1000.0, st.events,
      st.unknown_events, st.gaps, wall_s > 0 ? audio_s / wall_s : 0.0);
  if (writer) writer->close();
  if (rt != nullptr) rt->shutdown();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-speaker";
  program.node = "speaker";
  program.summary =
      "sig-speaker: who is talking, by Gaussian mixture models (a background model and "
      "MAP-adapted speakers)";
  program.add_options = [&](CLI::App& app) {
    app.add_option("--db", o.db, "Speaker database file (made by train-ubm and enroll)");
    app.add_option("--input", o.input,
                   "alsa:DEVICE, file:x.wav|x.flac (any rate), sim:scene.yaml (default: "
                   "source.input)");
    app.add_option("--pace", o.pace,
                   "realtime or fast (default: fast with --events-out, else realtime)");
    app.add_option("--events-out", o.events_out,
                   "Batch mode: write speaker events here (.jsonl or .siglog), no network");
    app.add_option("--record-dir", o.record_dir,
                   "Record what the node reads here (all channels as WAV + time sidecar)");
    app.add_option("--start-time-ns", o.start_time_ns,
                   "Capture time of the first frame (sim: scene time 0), in the node's clock");
    o.train_ubm = app.add_subcommand(
        "train-ubm",
        "Train the background model on many speakers' speech (replaces it; refused "
        "while speakers are enrolled)");
    o.train_ubm->add_option("--max-seconds", o.max_seconds,
                            "From each argument only the files that start in its first S seconds");
    o.train_ubm->add_option("--exclude", o.exclude, "Files never to read (held-out material)");
    o.train_ubm->add_option("files", o.files, "Audio files or folders (any rate)")->required();
    o.enroll = app.add_subcommand("enroll", "Enrol a speaker from recordings of their speech");
    o.enroll->add_option("--name", o.speaker_name, "The speaker's name")->required();
    o.enroll->add_option("--max-seconds", o.max_seconds,
                         "From each argument only the files that start in its first S seconds");
    o.enroll->add_flag("--replace", o.replace, "Enrol again a speaker already in the database");
    o.enroll->add_option("--exclude", o.exclude, "Files never to read (held-out material)");
    o.enroll->add_option("files", o.files, "Audio files or folders (any rate)")->required();
    o.list = app.add_subcommand("list", "List the background model and the enrolled speakers");
    o.remove = app.add_subcommand("remove", "Remove an enrolled speaker");
    o.remove->add_option("--name", o.speaker_name, "The speaker's name")->required();
    app.require_subcommand(0, 1);
  };
  program.run = [&](node::NodeContext& ctx) {
    try {
      return run(ctx, o);
    } catch (const speaker::DatabaseError& e) {
      ctx.log().error("{}", e.what());
      return 1;
    } catch (const speaker::NotEnoughSpeech& e) {
      ctx.log().error("{}", e.what());
      return 1;
    }
  };
  return node::run_node_main(argc, argv, program);
}

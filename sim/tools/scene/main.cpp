// sig-scene: renders a scene file into the recordings and ground truth a test or a replay needs.
//
//   sig-scene render config/scenes/paper2-two-speakers.yaml --out DIR
//
// writes DIR/audio.wav (48 kHz float; left ear, right ear, inner left, inner right),
// DIR/truth.jsonl (every 10 ms), DIR/motor.jsonl (the body yaw as motor-state events, the
// --motor-log of the offline nodes) and DIR/events.siglog (sensor events drawn from the truth with
// noise: the event level, for association and attention without the sensor nodes), and unless
// --skip-video: DIR/camera.avi, DIR/stereo_left.avi, DIR/stereo_right.avi (MJPG, each with a
// <video>.time.yaml frame-time sidecar) and DIR/disparity/NNNNNN.png (ground truth, 16 x px).
//
// The event level's settings: config/sim-events.yaml (in $SIGTRACK_CONFIG_DIR), then the scene's
// own `events:` section, then an `events:` section of --config FILE and --events.x.y overrides.
// --seed N replaces the scene's seed. The same scene, seed and options give the same bytes in
// every file (the WAV has no PEAK chunk: libsndfile stamps it with the wall-clock time).
//
//   sig-scene truth config/scenes/paper2-two-speakers.yaml --motor-log run.siglog
//       --start-time-ns N --out truth.jsonl
//
// writes the truth of a closed-loop run: the people where the scene puts them, seen from the body
// yaw the run's motor states give (capture time − N = scene time; linear between states), so
// that "in view" and "face visible" follow the body as it really turned, not the scene's script.
//
//   sig-scene people config/scenes/paper2-two-speakers.yaml
//
// prints one line per person, tab-separated: name, the folder of the face images the scene shows,
// those images' file names (comma-separated), the folder of the voice files it plays, and those
// files' names. The scripts enrol each person on the rest of those folders (material the scene
// never shows or plays: sim/README.md, "Material held out from enrolment").
#include <sndfile.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/eventlog/motor_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sim/events.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/scene_audio.hpp"
#include "sigtrack/sim/truth.hpp"
#include "sigtrack/sim/video.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

struct Options {
  std::string scene;
  std::string out;
  int channels = 4;
  bool skip_video = false;
  std::optional<std::uint64_t> seed;
  std::string motor_log;
  std::int64_t start_time_ns = 0;
};

void write_wav(const fs::path& path, const std::vector<float>& interleaved, int channels,
               int rate) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  if (f == nullptr)
    throw std::runtime_error("cannot write " + path.string() + ": " + sf_strerror(nullptr));
  // A float WAV gets a PEAK chunk holding the time of writing: the same render would differ.
  sf_command(f, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
  const auto frames =
      static_cast<sf_count_t>(interleaved.size() / static_cast<std::size_t>(channels));
  const auto written = sf_writef_float(f, interleaved.data(), frames);
  sf_close(f);
  if (written != frames) throw std::runtime_error("short write to " + path.string());
}

void write_motor_log(const fs::path& path, const sim::Scene& scene) {
  auto writer = eventlog::open_log_writer(path.string());
  std::uint64_t seq = 0;
  for (double t = 0.0; t <= scene.duration_s + 1e-9; t += sim::kTruthStep_s) {
    v1::MotorState m;
    const auto t_ns = static_cast<clock::Nanos>(std::llround(t * 1e9));
    m.mutable_header()->set_node("motor");
    m.mutable_header()->set_sequence(++seq);
    m.mutable_header()->set_capture_time_ns(t_ns);
    m.mutable_header()->set_local_capture_time_ns(t_ns);
    m.set_body_yaw_deg(sim::body_yaw_at(scene, t));
    m.set_velocity_deg_s(sim::body_yaw_rate_at(scene, t));
    m.set_target_yaw_deg(m.body_yaw_deg());
    m.set_mode(v1::MOTOR_REPLAY);
    eventlog::write_event(*writer, t_ns, m, "sig-scene");
  }
  writer->close();
}

int run_render(node::NodeContext& ctx, const Options& o) {
  if (o.channels != 2 && o.channels != 4)
    throw std::invalid_argument("--channels: expected 2 or 4");
  const auto t0 = std::chrono::steady_clock::now();
  sim::SceneOptions scene_options;
  scene_options.event_defaults = sim::load_event_noise_file(sim::default_event_noise_file());
  auto scene = sim::load_scene(o.scene, scene_options);
  if (const auto events = ctx.params().optional_section("events"))
    sim::read_event_noise(*events, scene.events);
  ctx.check_params();
  if (o.seed) scene.seed = *o.seed;
  ctx.log().info("scene {}: {:.1f} s, seed {}, {} people, head {}", o.scene, scene.duration_s,
                 scene.seed, scene.people.size(),
                 scene.robot.head_model == sim::HeadModelKind::kKemar ? "KEMAR" : "sphere");
  fs::create_directories(o.out);
  const fs::path out(o.out);
  const auto truth = sim::compute_truth(scene);
  sim::write_truth_jsonl(out / "truth.jsonl", truth);
  write_motor_log(out / "motor.jsonl", scene);
  ctx.log().info("wrote {} truth frames and the body-yaw log", truth.size());
  const auto events = sim::simulate_events(scene, truth);
  sim::write_event_log(out / "events.siglog", events);
  ctx.log().info("wrote {} event-level sensor events to events.siglog", events.size());
  const auto hrirs = sim::make_hrir_set(scene);
  const auto audio = sim::render_scene_audio(scene, *hrirs);
  write_wav(out / "audio.wav", audio.interleaved(o.channels), o.channels, audio.sample_rate_hz);
  if (!o.skip_video) {
    const auto faces = sim::FaceImages::load(scene);
    const auto frames = sim::write_camera_video(scene, faces, out / "camera.avi");
    std::size_t stereo_frames = 0;
    if (scene.robot.stereo_baseline_m > 0.0)
      stereo_frames = sim::write_stereo_videos(scene, faces, out / "stereo_left.avi",
                                               out / "stereo_right.avi", out / "disparity");
    ctx.log().info("wrote {} camera frames and {} stereo pairs with ground-truth disparity", frames,
                   stereo_frames);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctx.log().info(
      "rendered the {:.1f} s scene ({}-channel audio, truth, events{}) in {:.2f} s ({:.1f}x real "
      "time)",
      scene.duration_s, o.channels, o.skip_video ? "" : ", video, stereo", secs,
      scene.duration_s / secs);
  std::cout << "out=" << out.string() << " seed=" << scene.seed
            << " duration_s=" << scene.duration_s << " truth_frames=" << truth.size()
            << " render_s=" << secs << std::endl;
  return 0;
}

// The body yaw of every motor state in a log, in scene time, time-ordered.
std::vector<sim::YawSample> read_yaw_samples(const std::string& path, std::int64_t start_ns) {
  std::vector<sim::YawSample> yaw;
  for (const auto& m : eventlog::read_motor_states(path))
    yaw.push_back(
        {static_cast<double>(m.header().capture_time_ns() - start_ns) * 1e-9, m.body_yaw_deg()});
  if (yaw.empty()) throw std::runtime_error(path + ": no motor states (body yaw) in the log");
  return yaw;
}

// The folder of a person's material and the names of the files the scene uses from it; all of
// them must share one folder, or "the rest of the folder" would not be held-out material.
std::pair<fs::path, std::string> material_folder(const sim::Person& p,
                                                 const std::vector<fs::path>& files,
                                                 const char* what) {
  if (files.empty()) return {fs::path(), std::string()};
  const auto folder = files.front().parent_path();
  std::string names;
  for (const auto& f : files) {
    if (f.parent_path() != folder)
      throw std::runtime_error("person " + p.name + ": the " + what + " files lie in " +
                               folder.string() + " and " + f.parent_path().string() +
                               ": expected one folder per person");
    names += (names.empty() ? "" : ",") + f.filename().string();
  }
  return {folder, names};
}

int run_people(node::NodeContext& ctx, const Options& o) {
  sim::SceneOptions scene_options;
  scene_options.event_defaults = sim::load_event_noise_file(sim::default_event_noise_file());
  const auto scene = sim::load_scene(o.scene, scene_options);
  ctx.check_params();
  for (const auto& p : scene.people) {
    const auto [face_dir, faces] = material_folder(p, p.face_images, "face image");
    const auto [voice_dir, voices] = material_folder(p, p.voice, "voice");
    std::cout << p.name << '\t' << face_dir.string() << '\t' << faces << '\t' << voice_dir.string()
              << '\t' << voices << '\n';
  }
  std::cout << std::flush;
  return 0;
}

int run_truth(node::NodeContext& ctx, const Options& o) {
  sim::SceneOptions scene_options;
  scene_options.event_defaults = sim::load_event_noise_file(sim::default_event_noise_file());
  const auto scene = sim::load_scene(o.scene, scene_options);
  ctx.check_params();
  const auto yaw = read_yaw_samples(o.motor_log, o.start_time_ns);
  ctx.log().info("{}: {} motor states, scene time {:.2f} s to {:.2f} s", o.motor_log, yaw.size(),
                 yaw.front().t_s, yaw.back().t_s);
  if (yaw.back().t_s < 0.0 || yaw.front().t_s > scene.duration_s)
    ctx.log().warn(
        "the motor states lie outside the scene's 0 to {:.1f} s: is --start-time-ns right?",
        scene.duration_s);
  const auto truth = sim::compute_truth_for_yaw(scene, yaw);
  const fs::path out(o.out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  sim::write_truth_jsonl(out, truth);
  ctx.log().info("wrote {} truth frames for the recorded body yaw to {}", truth.size(),
                 out.string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App* render = nullptr;
  CLI::App* truth = nullptr;
  CLI::App* people = nullptr;
  node::NodeProgram program;
  program.program = "sig-scene";
  program.node = "scene";
  program.summary =
      "sig-scene: render a simulated scene into audio, video, stereo, ground truth and event logs";
  program.config_required = false;
  program.add_options = [&](CLI::App& app) {
    app.require_subcommand(1);
    render = app.add_subcommand("render", "Render a scene file into a folder");
    render->add_option("scene", o.scene, "Scene file (config/scenes/*.yaml)")
        ->required()
        ->check(CLI::ExistingFile);
    render->add_option("--out,-o", o.out, "Output folder")->required();
    render->add_option("--channels", o.channels, "2 (ears) or 4 (ears + inner body mics)")
        ->capture_default_str();
    render->add_flag("--skip-video", o.skip_video,
                     "Leave out the camera and stereo videos and the disparity images");
    render->add_option("--seed", o.seed, "Seed of every random draw (default: the scene's)");
    truth = app.add_subcommand(
        "truth", "Write a scene's truth for the body yaw of a recorded (closed-loop) run");
    truth->add_option("scene", o.scene, "Scene file (config/scenes/*.yaml)")
        ->required()
        ->check(CLI::ExistingFile);
    truth
        ->add_option("--motor-log", o.motor_log,
                     "Event log (.siglog or .jsonl) with the run's motor states")
        ->required()
        ->check(CLI::ExistingFile);
    truth
        ->add_option("--start-time-ns", o.start_time_ns,
                     "Capture time of the scene's time 0 in the log (the demo's start_time_ns)")
        ->capture_default_str();
    truth->add_option("--out,-o", o.out, "Output truth file (.jsonl)")->required();
    people = app.add_subcommand(
        "people", "List a scene's people and the folders of their face images and voice");
    people->add_option("scene", o.scene, "Scene file (config/scenes/*.yaml)")
        ->required()
        ->check(CLI::ExistingFile);
  };
  program.run = [&](node::NodeContext& ctx) {
    if (people->parsed()) return run_people(ctx, o);
    return truth->parsed() ? run_truth(ctx, o) : run_render(ctx, o);
  };
  return node::run_node_main(argc, argv, program);
}

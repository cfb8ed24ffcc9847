// sig-sound on the simulator's live source (`--input sim:SCENE`, what scripts/demo.sh runs),
// without the network: batch mode on a sim: input with --motor-log replays a closed loop, the
// log's motor states turning the rendered body as sig-motor's did live (audition/app/main.cpp).
//
// A 5 s scene written here: one talker (June's voice) standing at 20 deg in the room, 1.5 m away,
// in paper 1's room (3 x 3 x 2 m, RT60 0.1 s, 30 dB noise), talking from 0.5 s to 4.8 s.
//   1. What sig-sound reads from sim: (its --record-dir) is the offline render of the same scene
//      (sim::render_scene_audio, what sig-scene render writes), open loop and with the motor
//      holding the body at a fixed yaw: the live path adds nothing (no block-boundary or HRIR
//      switching artefacts).
//   2. With the motor's states holding the body at 30 deg while the scene's key-frames say 0, the
//      events are at the talker's closed-loop body azimuth 20 - 30 = -10 deg, not at the open-loop
//      20 deg; their F0 is the talker's; and a motor at rest (pwm 0, its velocity reading +-5 deg/s
//      of potentiometer noise, as in the demo's log) flags no event as motor noise.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/scene_audio.hpp"
#include "sound_scenes.hpp"

namespace sigtrack::audition::apptest {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTag = "sound-live-sim";
constexpr double kTalkerRoomDeg = 20.0;  // atan2(0.513, 1.410): the trajectory point below
constexpr double kMotorYawDeg = 30.0;
constexpr double kSpeechStartS = 0.5, kSpeechEndS = 4.8;
constexpr double kMotorCycleS = 0.1;  // both papers: a motor state every 100 ms

// `body_yaw` is the scene's open-loop key-frames (YAML flow list).
std::string scene_yaml(const fs::path& face, const std::string& body_yaw) {
  return R"(duration_s: 5
seed: 7
room:
  size_m: [3.0, 3.0, 2.0]
  rt60_s: 0.1
  noise_level_db: 30
robot:
  position_m: [0.4, 1.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head:
    model: kemar
    sphere_radius_m: 0.09
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
  - name: june
    face_images: [)" +
         face.string() + R"(]
    face_width_m: 0.15
    voice: [)" +
         voice_dir("fr_CA_f_June").string() + R"(/demo-congrats.wav]
    f0_hz: 210
    trajectory:
      - {t_s: 0.0, x_m: 1.810, y_m: 2.013}
    speaking:
      - {start_s: 0.5, end_s: 4.8}
    looking_away: []
    arm_out: []
body_yaw: )" +
         body_yaw +
         R"(
occluders: []
)";
}

struct Files {
  fs::path open_loop;  // key-frames: the body stays at 0
  fs::path at_30;      // key-frames: the body stays at 30 deg
};

const Files& files() {
  static const Files f = [] {
    const fs::path& dir = work_dir(kTag);
    // The scene needs a face image that exists (the audio never reads it): a 1 x 1 PGM.
    const fs::path face = dir / "face.pgm";
    std::ofstream(face, std::ios::binary) << "P5 1 1 255\n" << '\x80';
    Files out{dir / "open-loop.yaml", dir / "at-30.yaml"};
    std::ofstream(out.open_loop) << scene_yaml(face, "[]");
    std::ofstream(out.at_30) << scene_yaml(face, "[{t_s: 0.0, yaw_deg: 30}]");
    return out;
  }();
  return f;
}

// Motor states every 100 ms over the scene with the body at `yaw_deg`.
void write_motor_states(const fs::path& path, double yaw_deg, const char* mode,
                        bool noisy_velocity) {
  std::ofstream out(path);
  for (int k = 0; k * kMotorCycleS <= 5.0 + 1e-9; ++k) {
    const long long t_ns = std::llround(k * kMotorCycleS * 1e9);
    // At rest a potentiometer's derivative reads noise: +-5 deg/s (the demo log's size).
    const double v = noisy_velocity ? (k % 2 == 0 ? 5.0 : -5.0) : 0.0;
    char line[512];
    std::snprintf(line, sizeof line,
                  R"({"arrival_time_ns":"%lld","source":"motor","motor_state":{"header":{)"
                  R"("node":"motor","sequence":"%d","capture_time_ns":"%lld",)"
                  R"("local_capture_time_ns":"%lld"},"body_yaw_deg":%.3f,"velocity_deg_s":%.3f,)"
                  R"("pwm_duty":0,"target_yaw_deg":%.3f,"mode":"%s"}})",
                  t_ns, k + 1, t_ns, t_ns, yaw_deg, v, yaw_deg, mode);
    out << line << '\n';
  }
}

std::vector<std::vector<float>> read_wav(const fs::path& path) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr) throw std::runtime_error("cannot read " + path.string());
  std::vector<float> interleaved(static_cast<std::size_t>(info.frames * info.channels));
  sf_readf_float(f, interleaved.data(), info.frames);
  sf_close(f);
  std::vector<std::vector<float>> ch(static_cast<std::size_t>(info.channels),
                                     std::vector<float>(static_cast<std::size_t>(info.frames)));
  for (std::size_t i = 0; i < static_cast<std::size_t>(info.frames); ++i)
    for (std::size_t c = 0; c < ch.size(); ++c) ch[c][i] = interleaved[i * ch.size() + c];
  return ch;
}

// Largest |live - offline| over both ears, and the offline's largest |sample|.
std::pair<double, double> compare_with_offline(const fs::path& scene_file,
                                               const fs::path& recorded) {
  const sim::Scene scene = sim::load_scene(scene_file);
  const auto hrirs = sim::make_hrir_set(scene, kFs);
  const sim::SceneAudio offline = sim::render_scene_audio(scene, *hrirs, kFs);
  const auto live = read_wav(recorded);
  EXPECT_EQ(live.size(), 2U) << "sig-sound asks the simulator for the ears only";
  EXPECT_EQ(live.at(0).size(), offline.ears.left.size());
  double diff = 0.0, peak = 0.0;
  const std::size_t n = std::min(live.at(0).size(), offline.ears.left.size());
  for (std::size_t i = 0; i < n; ++i) {
    diff = std::max({diff, std::abs(static_cast<double>(live[0][i]) - offline.ears.left[i]),
                     std::abs(static_cast<double>(live[1][i]) - offline.ears.right[i])});
    peak = std::max({peak, std::abs(static_cast<double>(offline.ears.left[i])),
                     std::abs(static_cast<double>(offline.ears.right[i]))});
  }
  return {diff, peak};
}

// The same rendering in float either way; an artefact (a click at a block boundary, a switched
// HRIR) would be of the order of the speech itself (peaks ~1e-2 at 1.5 m, -40 dBFS), so a
// tolerance far below it and above float rounding of a sum of a few terms (~1e-9) separates them.
constexpr double kSameRenderTolerance = 1e-7;

TEST(LiveSim, OpenLoopAudioIsTheOfflineRender) {
  const fs::path& dir = work_dir(kTag);
  const auto r = run_sig_sound("sim:" + files().open_loop.string(), dir, "open-loop",
                               {"--record-dir", (dir / "rec-open").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto [diff, peak] = compare_with_offline(files().open_loop, dir / "rec-open/sound.wav");
  std::printf("  open loop: max |live - offline| %.3g (offline peak %.3g)\n", diff, peak);
  EXPECT_GT(peak, 1e-3) << "the scene has speech";
  EXPECT_LE(diff, kSameRenderTolerance);
}

TEST(LiveSim, AMotorHoldingAYawRendersAsThatYawsKeyFrame) {
  const fs::path& dir = work_dir(kTag);
  write_motor_states(dir / "still-30.jsonl", kMotorYawDeg, "MOTOR_HOLDING", false);
  const auto r = run_sig_sound("sim:" + files().at_30.string(), dir, "still-30",
                               {"--motor-log", (dir / "still-30.jsonl").string(), "--record-dir",
                                (dir / "rec-30").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto [diff, peak] = compare_with_offline(files().at_30, dir / "rec-30/sound.wav");
  std::printf("  closed loop at 30 deg: max |live - offline| %.3g (offline peak %.3g)\n", diff,
              peak);
  EXPECT_GT(peak, 1e-3);
  EXPECT_LE(diff, kSameRenderTolerance);
}

double angle_error(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

// The dry voice's F0 at t: the normalised autocorrelation's best lag over 40 ms (two periods of
// the slowest voice) within the pipeline's F0 range (80-400 Hz, config/sound.yaml); 0 when it is
// not clearly periodic (peak < 0.6: unvoiced, a transition).
double dry_f0_hz(const std::vector<float>& dry, double t_s) {
  const auto n = static_cast<std::ptrdiff_t>(0.04 * kFs);
  const auto a = static_cast<std::ptrdiff_t>(t_s * kFs) - n / 2;
  if (a < 0 || a + 2 * n > static_cast<std::ptrdiff_t>(dry.size())) return 0.0;
  double best = 0.0;
  int best_lag = 0;
  for (int lag = kFs / 400; lag <= kFs / 80; ++lag) {
    double xy = 0.0, xx = 0.0, yy = 0.0;
    for (std::ptrdiff_t i = a; i < a + n; ++i) {
      xy += static_cast<double>(dry[i]) * dry[i + lag];
      xx += static_cast<double>(dry[i]) * dry[i];
      yy += static_cast<double>(dry[i + lag]) * dry[i + lag];
    }
    const double r = xx > 0.0 && yy > 0.0 ? xy / std::sqrt(xx * yy) : 0.0;
    if (r > best) {
      best = r;
      best_lag = lag;
    }
  }
  return best >= 0.6 ? static_cast<double>(kFs) / best_lag : 0.0;
}

TEST(LiveSim, EventsFollowTheMotorsYawNotTheScenesKeyFrames) {
  const fs::path& dir = work_dir(kTag);
  write_motor_states(dir / "rest-30.jsonl", kMotorYawDeg, "MOTOR_TRACKING", true);
  const std::vector<std::string> common{"--motor-log", (dir / "rest-30.jsonl").string()};
  std::vector<std::string> gcc = common;
  gcc.insert(gcc.end(), {"--audition.localization.method", "gcc_phat"});
  const fs::path input = "sim:" + files().open_loop.string();
  const auto runs =
      run_sig_sound_all({{input, "rest-30-paper", common}, {input, "rest-30-gcc", gcc}}, dir,
                        std::chrono::seconds(60));
  for (const auto& r : runs) ASSERT_EQ(r.exit_code, 0) << r.err;

  const double closed_loop_deg = kTalkerRoomDeg - kMotorYawDeg;  // -10
  const double open_loop_deg = kTalkerRoomDeg;                   // what ignoring the motor gives
  const sim::Scene scene = sim::load_scene(files().open_loop);
  const std::vector<float> dry = sim::speech_track(scene.people.at(0), scene.duration_s, kFs);

  struct Figures {
    std::size_t events = 0, within10 = 0, within15 = 0, at_open_loop = 0, motor_flagged = 0;
    std::size_t f0_judged = 0, f0_match = 0;  // the strongest group of each cycle
    std::vector<double> f0_ratio;             // event F0 / the dry voice's
  };
  std::vector<Figures> fig(runs.size());
  // The strongest harmonic group of each cycle (its frame's capture time) is the talker's voice;
  // the weaker ones of the same cycle are partly its reverberation (a few per cycle, F0s between
  // the harmonics), whose F0 need not be the voice's.
  const auto strongest = [](const std::vector<Event>& events, const Event& e) {
    return std::none_of(events.begin(), events.end(), [&](const Event& o) {
      return o.capture_s == e.capture_s && o.power_db > e.power_db;
    });
  };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (const Event& e : runs[k].events) {
      // Within the speech and its reverberation (RT60 0.1 s).
      if (e.time_s < kSpeechStartS || e.time_s > kSpeechEndS + 0.2) continue;
      auto& f = fig[k];
      ++f.events;
      const double err = angle_error(e.azimuth_deg, closed_loop_deg);
      f.within10 += err <= 10.0;
      f.within15 += err <= 15.0;
      f.at_open_loop += angle_error(e.azimuth_deg, open_loop_deg) <= 10.0;
      f.motor_flagged += e.motor_noise;
      if (const double f0 = dry_f0_hz(dry, e.time_s); f0 > 0.0 && strongest(runs[k].events, e)) {
        ++f.f0_judged;
        f.f0_match += std::abs(e.f0_hz / f0 - 1.0) <= 0.1;
        f.f0_ratio.push_back(e.f0_hz / f0);
      }
    }
  }
  const char* names[] = {"paper", "gcc_phat"};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& f = fig[k];
    const auto share = [&](std::size_t v, std::size_t of) {
      return of > 0 ? static_cast<double>(v) / static_cast<double>(of) : 0.0;
    };
    std::printf(
        "  %-8s %zu events: within 10 deg of the closed-loop truth %.2f, 15 deg %.2f; within 10 "
        "deg of the open-loop azimuth %.2f; strongest group's F0 within 10 %% of the dry voice's "
        "%.2f (of %zu); "
        "flagged motor noise %zu\n",
        names[k], f.events, share(f.within10, f.events), share(f.within15, f.events),
        share(f.at_open_loop, f.events), share(f.f0_match, f.f0_judged), f.f0_judged,
        f.motor_flagged);
    ASSERT_GT(f.events, 20U) << names[k] << ": 4.3 s of speech gives ~100 cycles of 30 ms";
    // A body rendered at the scene's 0 deg instead would put the events at +20 deg: 30 deg from
    // the closed-loop truth, so an event cannot count for both.
    EXPECT_LE(share(f.at_open_loop, f.events), 0.1) << names[k];
    // The motor is at rest (pwm 0) throughout: its velocity noise is not motor noise.
    EXPECT_EQ(f.motor_flagged, 0U) << names[k];
  }
  // GCC-PHAT places 79-85 % of voiced blocks within 10 deg on one-talker scenes at RT60 0.1-0.2 s
  // (test_accuracy_one_talker's figures): a body that follows the motor keeps it there.
  EXPECT_GE(static_cast<double>(fig[1].within10) / fig[1].events, 0.75);
  // The paper's method on the same scene: the one-talker figures are 77-82 % of blocks within
  // 10 deg at RT60 0.1 s with crossed heads; per event (not per block: the weaker groups count
  // too) and with the default epipolar model on a KEMAR head it is less, so held at within
  // 15 deg, half of the events.
  EXPECT_GE(static_cast<double>(fig[0].within15) / fig[0].events, 0.5);
  // F0: June's voice spans 150-270 Hz (10-90 %, dry), so a median ratio off by more than 10 %
  // means that most events are octave errors or some other harmonic source (a motor's whine);
  // half of them at least within 10 % of the voice (the rest: octave errors, track onsets).
  auto& ratio = fig[0].f0_ratio;
  ASSERT_FALSE(ratio.empty());
  std::nth_element(ratio.begin(), ratio.begin() + static_cast<std::ptrdiff_t>(ratio.size() / 2),
                   ratio.end());
  const double median = ratio[ratio.size() / 2];
  std::printf("  paper: median F0 / dry F0 %.3f\n", median);
  EXPECT_NEAR(median, 1.0, 0.1);
  EXPECT_GE(static_cast<double>(fig[0].f0_match) / static_cast<double>(fig[0].f0_judged), 0.5);
}

}  // namespace
}  // namespace sigtrack::audition::apptest

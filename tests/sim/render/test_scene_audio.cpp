// A scene's rendered microphone signals against the scene's own geometry: the talker is heard only
// while speaking, from the side and at the interaural delay its body-frame direction implies, and
// a turned body changes that delay by the turn. Plus sig-scene render's files.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>

#include "../../support/scene_cache.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/scene_audio.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::sim {
namespace {

using namespace std::chrono_literals;

// A real recorded voice (Debian alsa-utils), 1.4 s.
constexpr const char* kVoice = "/usr/share/sounds/alsa/Front_Center.wav";
// Scenes need a face even when only sound is rendered: ORL's, from ../shared (DATA.md).

// Robot at (2, 2) facing +x; a talker 2 m away at world azimuth `azimuth_deg`, speaking
// 0.5-1.5 s of 2 s; anechoic, silent room; sphere head of radius 9 cm.
std::string scene_yaml(double azimuth_deg, double body_yaw_deg) {
  const double a = geometry::deg_to_rad(azimuth_deg);
  return fmt::format(R"(duration_s: 2
seed: 7
room: {{size_m: [6, 6, 3], rt60_s: 0, noise_level_db: 0}}
robot:
  position_m: [2.0, 2.0]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: {}
  head: {{model: sphere, sphere_radius_m: 0.09}}
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {{width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}}
  stereo: {{baseline_m: 0.12}}
people:
  - name: talker
    face_images: [$SIG_DATA_DIR/data/orl_faces/s1/6.pgm]
    voice: [{}]
    face_width_m: 0.15
    f0_hz: 200
    head_height_m: 1.2
    trajectory: [{{t_s: 0.0, x_m: {:.6f}, y_m: {:.6f}}}]
    speaking: [{{start_s: 0.5, end_s: 1.5}}]
)",
                     body_yaw_deg, kVoice, 2.0 + 2.0 * std::cos(a), 2.0 + 2.0 * std::sin(a));
}

Scene load(double azimuth_deg, double body_yaw_deg) {
  SceneOptions o;
  o.check_files = true;
  return load_scene_string(scene_yaml(azimuth_deg, body_yaw_deg), "test-scene", "/", o);
}

double energy(const std::vector<float>& x, double a_s, double b_s, int fs) {
  double e = 0;
  for (auto i = static_cast<std::size_t>(a_s * fs); i < static_cast<std::size_t>(b_s * fs); ++i)
    e += static_cast<double>(x[i]) * x[i];
  return e / ((b_s - a_s) * fs);
}

// Lag (samples) maximising sum left[i] * right[i - lag]: positive = right lags = left leads.
int itd_lag(const StereoSignal& s, double a_s, double b_s, int max_lag) {
  const int fs = s.sample_rate_hz;
  double best = -1e300;
  int best_lag = 0;
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    double c = 0;
    for (auto i = static_cast<std::size_t>(a_s * fs); i < static_cast<std::size_t>(b_s * fs); ++i)
      c += static_cast<double>(s.left[i]) *
           s.right[static_cast<std::size_t>(static_cast<long>(i) + lag)];
    if (c > best) {
      best = c;
      best_lag = lag;
    }
  }
  return best_lag;
}

TEST(SceneAudio, TalkerIsHeardOnlyWhileSpeakingFromItsSide) {
  ASSERT_TRUE(std::filesystem::exists(kVoice)) << "needs the Debian package alsa-utils";
  const Scene scene = load(60.0, 0.0);
  const auto hrirs = make_hrir_set(scene);
  const auto audio = render_scene_audio(scene, *hrirs);
  const int fs = audio.sample_rate_hz;
  ASSERT_EQ(audio.ears.left.size(), static_cast<std::size_t>(2 * fs));
  ASSERT_EQ(audio.inner_left.size(), audio.ears.left.size());
  // Speech against silence (anechoic, no noise, the body still): far more than 40 dB apart.
  const double on = energy(audio.ears.left, 0.6, 1.4, fs);
  const double off = energy(audio.ears.left, 1.7, 1.95, fs);
  EXPECT_GT(on, 1e4 * off + 1e-20);
  // Left side source: the left ear is louder.
  EXPECT_GT(on, energy(audio.ears.right, 0.6, 1.4, fs));
}

TEST(SceneAudio, InterauralDelayFollowsTheBodyFrameDirection) {
  ASSERT_TRUE(std::filesystem::exists(kVoice)) << "needs the Debian package alsa-utils";
  const double radius_m = 0.09, c = 343.0;
  auto lag_for = [](double world_az, double yaw) {
    const Scene scene = load(world_az, yaw);
    const auto hrirs = make_hrir_set(scene);
    return itd_lag(render_scene_audio(scene, *hrirs).ears, 0.6, 1.4, 48);
  };
  for (const auto& [world_az, yaw] :
       std::vector<std::pair<double, double>>{{60, 0}, {60, 30}, {-45, 0}}) {
    const int lag = lag_for(world_az, yaw);
    const double body = geometry::deg_to_rad(world_az - yaw);  // DESIGN.md: world = body + yaw
    // A rigid sphere's delay lies between Woodworth's high-frequency value a(θ + sin θ)/c and
    // Kuhn's (1977) low-frequency limit 3a sin θ / c; speech, mostly below 1 kHz, sits near the
    // latter. One sample of slack each side for the lag's quantisation.
    const double woodworth = radius_m * (std::abs(body) + std::sin(std::abs(body))) / c * 48000;
    const double kuhn = 3 * radius_m * std::sin(std::abs(body)) / c * 48000;
    EXPECT_GE(std::abs(lag), woodworth - 1) << "world " << world_az << " yaw " << yaw;
    EXPECT_LE(std::abs(lag), kuhn + 1) << "world " << world_az << " yaw " << yaw;
    EXPECT_EQ(lag > 0, body > 0) << "left leads for a source on the left";
  }
  // Turning the body by +30° makes a talker at 60° sound exactly like one at 30° ahead of a still
  // body: the rendering follows the body-frame direction.
  EXPECT_NEAR(lag_for(60, 30), lag_for(30, 0), 1.0);
}

TEST(SceneAudio, SameSeedSameSignal) {
  ASSERT_TRUE(std::filesystem::exists(kVoice)) << "needs the Debian package alsa-utils";
  const Scene scene = load(30.0, 0.0);
  const auto hrirs = make_hrir_set(scene);
  const auto a = render_scene_audio(scene, *hrirs);
  const auto b = render_scene_audio(scene, *hrirs);
  EXPECT_EQ(a.ears.left, b.ears.left);
  EXPECT_EQ(a.inner_right, b.inner_right);
}

TEST(SigScene, RenderWritesAudioTruthAndBodyYaw) {
  ASSERT_TRUE(std::filesystem::exists(kVoice)) << "needs the Debian package alsa-utils";
  // Rendered once per sig-scene build and kept ($SIGTRACK_SCENE_CACHE, tests/support/scene_cache).
  const auto render = sigtrack::testing::SceneCache::from_env().render_text(scene_yaml(45.0, 20.0));
  const std::filesystem::path out = render.dir;
  SF_INFO info{};
  SNDFILE* f = sf_open((out / "audio.wav").c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  sf_close(f);
  EXPECT_EQ(info.channels, 4);
  EXPECT_EQ(info.samplerate, 48000);
  EXPECT_EQ(info.frames, 96000);
  const auto truth = read_truth_jsonl(out / "truth.jsonl");
  ASSERT_EQ(truth.size(), 201u);  // every 10 ms over 2 s, both ends
  EXPECT_NEAR(truth[100].people[0].world_azimuth_deg, 45.0, 1e-6);
  EXPECT_NEAR(truth[100].people[0].body_azimuth_deg, 25.0, 1e-6);
  auto motor = eventlog::open_log_reader((out / "motor.jsonl").string());
  std::size_t n = 0;
  while (auto r = motor->next()) {
    auto m = eventlog::parse_event(*r);
    ASSERT_NE(m, nullptr);
    EXPECT_NEAR(static_cast<const v1::MotorState&>(*m).body_yaw_deg(), 20.0, 1e-9);
    ++n;
  }
  EXPECT_EQ(n, 201u);
  // The event level: sensor events from the truth, readable, with the talker's sound events.
  auto events = eventlog::open_log_reader((out / "events.siglog").string());
  std::size_t sound = 0;
  while (auto r = events->next()) sound += r->type == v1::SOUND_EVENT ? 1 : 0;
  EXPECT_FALSE(events->error().has_value());
  EXPECT_GT(sound, 0u);
  // Camera and stereo videos at the scene's frame rate (2 s at 30 fps), with their sidecars.
  for (const char* video : {"camera.avi", "stereo_left.avi", "stereo_right.avi"}) {
    EXPECT_TRUE(std::filesystem::exists(out / video)) << video;
    EXPECT_TRUE(std::filesystem::exists(out / (std::string(video) + ".time.yaml"))) << video;
  }
  EXPECT_TRUE(std::filesystem::exists(out / "disparity/000059.png"));
}

}  // namespace
}  // namespace sigtrack::sim

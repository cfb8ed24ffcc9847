// The simulator's live audio source (sim/live) and the streaming scene renderer under it: the
// same yaw trajectory gives the offline rendering, a turn of the body reported by the motor moves
// a talker's interaural delay by what the head model predicts and without a click, the motor noise
// follows the reported turning rate, sources on one scene clock hear the same samples, realtime
// pace waits for the clock, and a bad scene path is a SourceError naming the file.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <mutex>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../../support/temp_dir.hpp"
#include "../audio/audio_test_util.hpp"
#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sim/live_audio_source.hpp"
#include "sigtrack/sim/motor_noise.hpp"
#include "sigtrack/sim/scene_audio.hpp"
#include "sigtrack/sources/audio_source.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
using clock::Nanos;
using sources::AudioSourceOptions;
using sources::Pace;
using namespace std::chrono_literals;

constexpr int kFs = 48000;
constexpr Nanos kSec = clock::kNanosPerSecond;
// Recorded voices (Debian alsa-utils), 1.4 s and 1.2 s.
constexpr const char* kVoiceA = "/usr/share/sounds/alsa/Front_Center.wav";
constexpr const char* kVoiceB = "/usr/share/sounds/alsa/Front_Left.wav";

struct Talker {
  std::string voice;
  double x_m = 4.0, y_m = 2.5;
  std::string speaking;  // empty: all along
  int orl_subject = 1;
};

// Robot at (2, 2.5) in a 6 x 5 x 3 m room, facing +x, head (and the talkers' heads) at 1.2 m.
std::string scene_yaml(double duration_s, const std::string& head_model, double rt60_s,
                       double noise_db, const std::vector<Talker>& talkers) {
  std::ostringstream y;
  y << "duration_s: " << duration_s << "\nseed: 11\n"
    << "room: {size_m: [6, 5, 3], rt60_s: " << rt60_s << ", noise_level_db: " << noise_db << "}\n"
    << R"(robot:
  position_m: [2.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: )"
    << head_model << R"(, sphere_radius_m: 0.09}
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
)";
  for (std::size_t i = 0; i < talkers.size(); ++i) {
    const Talker& t = talkers[i];
    y << "  - name: p" << i << "\n"
      << "    face_images: [$SIG_DATA_DIR/data/orl_faces/s" << t.orl_subject << "/6.pgm]\n"
      << "    voice: [" << t.voice << "]\n"
      << "    face_width_m: 0.15\n    f0_hz: 150\n    head_height_m: 1.2\n"
      << "    trajectory: [{t_s: 0.0, x_m: " << t.x_m << ", y_m: " << t.y_m << "}]\n"
      << "    speaking: "
      << (t.speaking.empty() ? "[{start_s: 0.0, end_s: " + std::to_string(duration_s) + "}]"
                             : t.speaking)
      << "\n";
  }
  return y.str();
}

// World azimuth `az_deg` at `r_m` from the robot.
Talker talker_at(const std::string& voice, double az_deg, double r_m = 2.0) {
  Talker t;
  t.voice = voice;
  t.x_m = 2.0 + r_m * std::cos(geometry::deg_to_rad(az_deg));
  t.y_m = 2.5 + r_m * std::sin(geometry::deg_to_rad(az_deg));
  return t;
}

void write_wav(const fs::path& path, const std::vector<float>& x) {
  SF_INFO info{};
  info.samplerate = kFs;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  sf_write_float(f, x.data(), static_cast<sf_count_t>(x.size()));
  sf_close(f);
}

std::vector<float> tone(double hz, double seconds) {
  std::vector<float> x(static_cast<std::size_t>(seconds * kFs));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(0.5 * std::sin(2.0 * std::numbers::pi * hz * i / kFs));
  return x;
}

bool have_data() {
  const fs::path data = default_data_dir();
  return std::filesystem::exists(kVoiceA) && std::filesystem::exists(kVoiceB) && !data.empty() &&
         std::filesystem::exists(data / "data/orl_faces/s1/6.pgm");
}
#define REQUIRE_DATA()                                                \
  if (!have_data())                                                   \
  GTEST_FAIL() << "needs alsa-utils' sounds and the ORL faces under " \
                  "$SIG_DATA_DIR (DATA.md)"

// Motor states every 10 ms over [from_s, to_s] of scene time (capture = start + t), of a body
// whose yaw and velocity are given per time.
template <class Yaw, class Velocity>
void feed_trajectory(BodyYawFeed& feed, Nanos start_ns, double from_s, double to_s, Yaw yaw,
                     Velocity velocity) {
  for (int k = static_cast<int>(std::lround(from_s * 100)); k <= std::lround(to_s * 100); ++k) {
    const double t = k / 100.0;
    feed.update({start_ns + k * 10 * clock::kNanosPerMilli, yaw(t), velocity(t)});
  }
}

// Everything a source gives, one block at a time of `frames` frames.
struct Read {
  std::vector<float> samples;
  std::vector<sources::AudioBlock> blocks;  // without their samples
  std::vector<std::size_t> frames;          // of each block
};
Read read_all(sources::AudioSource& source, std::size_t frames) {
  Read r;
  while (auto b = source.read(frames)) {
    r.samples.insert(r.samples.end(), b->samples.begin(), b->samples.end());
    r.frames.push_back(b->frames());
    b->samples.clear();
    r.blocks.push_back(std::move(*b));
  }
  return r;
}

// Channel c of interleaved samples over [a_s, b_s).
std::vector<float> channel(const std::vector<float>& x, int channels, int c, double a_s = 0,
                           double b_s = 1e9) {
  std::vector<float> out;
  const std::size_t frames = x.size() / static_cast<std::size_t>(channels);
  const auto a = static_cast<std::size_t>(a_s * kFs);
  const auto b = std::min(frames, static_cast<std::size_t>(std::min(b_s, 1e6) * kFs));
  for (std::size_t i = a; i < b; ++i) out.push_back(x[i * channels + c]);
  return out;
}

double rms(const std::vector<float>& x) {
  return x.empty() ? 0.0 : std::sqrt(test::energy(x) / static_cast<double>(x.size()));
}

double peak(const std::vector<float>& x) {
  double m = 0;
  for (float v : x) m = std::max(m, static_cast<double>(std::abs(v)));
  return m;
}

std::unique_ptr<sources::AudioSource> open(const fs::path& scene, clock::Clock& clock,
                                           std::shared_ptr<const BodyYawFeed> feed, Pace pace,
                                           std::optional<Nanos> start_ns = std::nullopt,
                                           std::optional<int> channels = std::nullopt) {
  AudioSourceOptions o;
  o.pace = pace;
  o.start_time_ns = start_ns;
  o.expect_channels = channels;
  return open_live_audio_source(sources::parse_input_uri("sim:" + scene.string()), o, clock,
                                std::move(feed));
}

TEST(LiveAudio, SameYawTrajectoryGivesTheOfflineRendering) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  Talker b = talker_at(kVoiceB, -30.0, 1.5);
  b.speaking = "[{start_s: 0.3, end_s: 1.8}]";
  b.orl_subject = 2;
  const auto path =
      tmp.write("scene.yaml", scene_yaml(2.0, "kemar", 0.3, 30, {talker_at(kVoiceA, 60.0), b}));
  // The body turns at 25 deg/s all along (so the motor noise runs too): the feed gets states
  // from before the start to after the end; the offline scene the same line as key-frames.
  const Nanos start = 7 * kSec;
  auto yaw = [](double t) { return -10.0 + 25.0 * t; };
  auto feed = std::make_shared<BodyYawFeed>();
  feed_trajectory(*feed, start, -0.5, 2.5, yaw, [](double) { return 25.0; });
  Scene offline_scene = load_scene(path);
  offline_scene.body_yaw = {{-1.0, yaw(-1.0)}, {3.0, yaw(3.0)}};  // beyond [0, duration]
  const auto hrirs = make_hrir_set(offline_scene);
  const auto offline = render_scene_audio(offline_scene, *hrirs).interleaved(4);

  clock::ManualClock clock(0);
  const auto source = open(path, clock, feed, Pace::kFast, start);
  EXPECT_EQ(source->format(), (sources::AudioFormat{kFs, 4}));
  const Read live = read_all(*source, 441);  // reads straddle the renderer's 1024-sample blocks
  ASSERT_EQ(live.samples.size(), offline.size());
  ASSERT_EQ(live.blocks.size(), (2 * kFs + 440) / 441);
  std::uint64_t frame = 0;
  for (std::size_t k = 0; k < live.blocks.size(); ++k) {
    ASSERT_EQ(live.blocks[k].first_frame_index, frame);
    ASSERT_EQ(live.blocks[k].capture_time_ns, start + sources::frame_offset_ns(frame, kFs));
    frame += live.frames[k];
  }
  double max_diff = 0;
  for (std::size_t i = 0; i < offline.size(); ++i)
    max_diff = std::max(max_diff, static_cast<double>(std::abs(live.samples[i] - offline[i])));
  // Float rounding: the feed's yaw is the key-frames' to ~1e-8 deg (capture times are whole
  // nanoseconds), every other input is the same, so only rounding differs (float sums of ~50
  // paths: ~1e-6 of the peak). A yaw off by 0.1 deg would differ by ~1e-3 of the peak.
  EXPECT_LE(max_diff, 1e-5 * peak(offline)) << "max |live - offline| " << max_diff;
  EXPECT_GT(peak(offline), 0.0);
  // And the rendering did turn: open loop (the scene's still body) is another signal.
  clock::ManualClock clock2(0);
  const auto open_loop = read_all(*open(path, clock2, nullptr, Pace::kFast, start), 4800);
  double open_loop_diff = 0;
  for (std::size_t i = 0; i < offline.size(); ++i)
    open_loop_diff = std::max(open_loop_diff, std::abs(double(open_loop.samples[i] - offline[i])));
  EXPECT_GT(open_loop_diff, 0.1 * peak(offline));
}

// Interaural delay (samples, > 0 when the left ear leads) of 8192 samples from `from_s`: the
// phase slope of the cross-spectrum over 0.1-12 kHz (test::band_xcorr_lag). A time-domain peak
// would weigh in the band near Nyquist, where the renderer's fractional-delay filter rolls off;
// below 12 kHz it is flat, so rendering must keep the HRIR pair's own value.
double itd_samples(const std::vector<float>& l, const std::vector<float>& r) {
  return test::band_xcorr_lag(l, r, kFs, 100.0, 12000.0, 40.0);
}
std::vector<float> segment(const std::vector<float>& x, int channels, int c, double from_s) {
  return channel(x, channels, c, from_s, from_s + 8192.0 / kFs);
}

TEST(LiveAudio, TurnOfTheBodyMovesTheInterauralDelayByTheHeadModel) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  // White noise as the voice: the rendered cross-correlation is then the HRIR pair's own.
  write_wav(tmp / "noise.wav", test::white_noise(3 * kFs, 5, 0.1F));
  Talker t = talker_at((tmp / "noise.wav").string(), 60.0);
  t.speaking = "[{start_s: 0.0, end_s: 3.0}]";
  const auto path = tmp.write("scene.yaml", scene_yaml(3.0, "sphere", 0.0, 0, {t}));
  // Still until 1.0 s, then +30 deg at 60 deg/s, still again from 1.5 s.
  const Nanos start = 2 * kSec;
  auto feed = std::make_shared<BodyYawFeed>();
  feed_trajectory(
      *feed, start, 0.0, 3.0, [](double s) { return std::clamp(60.0 * (s - 1.0), 0.0, 30.0); },
      [](double s) { return s >= 1.0 && s < 1.5 ? 60.0 : 0.0; });
  clock::ManualClock clock(0);
  const Read live = read_all(*open(path, clock, feed, Pace::kFast, start, 2), 960);
  const double before =
      itd_samples(segment(live.samples, 2, 0, 0.5), segment(live.samples, 2, 1, 0.5));
  const double after =
      itd_samples(segment(live.samples, 2, 0, 2.0), segment(live.samples, 2, 1, 2.0));
  // The head model's prediction: body azimuth 60 deg before, 30 after. (a) the sphere's own
  // HRIR pair through the same estimator (what the rendering must reproduce); (b) Woodworth.
  const SphereHrirSet::Params params = [] {
    SphereHrirSet::Params p;
    p.head_radius_m = 0.09;
    return p;
  }();
  const SphereHrirSet sphere(params);
  auto hrir_itd = [&](double az) {
    const HrirPair h = sphere.hrir(az, 0.0);
    return itd_samples(h.left, h.right);
  };
  const double predicted = hrir_itd(30.0) - hrir_itd(60.0);
  // 0.1 sample: the estimator steps by 0.02 sample and its value on 8192 samples of noise
  // scatters by a few hundredths around the HRIRs' own (exact) one.
  EXPECT_NEAR(after - before, predicted, 0.1) << "before " << before << " after " << after;
  const geometry::HeadModel head(0.09);
  const double woodworth = (head.itd_s(30.0) - head.itd_s(60.0)) * kFs;  // about -11.2
  // 1.5 samples: the head-shadow filters add a phase of their own on top of Woodworth's pure
  // delay (see tests/sim/audio/test_hrir.cpp, BroadbandDelaysFollowWoodworth); here ~0.6.
  EXPECT_NEAR(after - before, woodworth, 1.5);
  EXPECT_GT(before, 0.0) << "the talker is on the left";
}

// Largest |difference of order `order`| of both ears over [a_s, b_s).
double max_step(const std::vector<float>& l, const std::vector<float>& r, int order) {
  double m = 0;
  for (const auto* x : {&l, &r}) {
    for (std::size_t i = 2; i < x->size(); ++i) {
      const double d1 = (*x)[i] - (*x)[i - 1];
      const double d2 = d1 - ((*x)[i - 1] - (*x)[i - 2]);
      m = std::max(m, std::abs(order == 1 ? d1 : d2));
    }
  }
  return m;
}

TEST(LiveAudio, NoClickWhenTheMotorTurnsTheBody) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  write_wav(tmp / "tone.wav", tone(500.0, 2.0));
  Talker t = talker_at((tmp / "tone.wav").string(), 60.0);
  const auto path = tmp.write("scene.yaml", scene_yaml(2.0, "sphere", 0.0, 0, {t}));
  const Scene scene = load_scene(path);
  const auto hrirs = make_hrir_set(scene);
  // A fast turn, 30 deg in 100 ms from 1.0 s, reported every 10 ms. Rendered through the streaming
  // renderer with the feed's yaw and the rate left at 0: the motor noise (broadband by design,
  // louder than the voice at speed) would drown the measure; its own continuity is the rate
  // interpolated every millisecond (MotorNoiseStream).
  const Nanos start = 0;
  BodyYawFeed feed;
  feed_trajectory(
      feed, start, 0.0, 2.0, [](double s) { return std::clamp(300.0 * (s - 1.0), 0.0, 30.0); },
      [](double s) { return s >= 1.0 && s < 1.1 ? 300.0 : 0.0; });
  auto render = [&](BodyMotionFn motion) {
    SceneAudioStream stream(scene, *hrirs, std::move(motion));
    std::vector<float> l(stream.total_samples()), r(stream.total_samples());
    stream.render(l.size(), {l, r, {}, {}});
    return std::pair{l, r};
  };
  auto window = [](const std::vector<float>& x, double a_s, double b_s) {
    return std::vector<float>(x.begin() + static_cast<std::ptrdiff_t>(a_s * kFs),
                              x.begin() + static_cast<std::ptrdiff_t>(b_s * kFs));
  };
  const auto turning = render([&](double s) {
    return BodyMotion{*feed.yaw_at(start + static_cast<Nanos>(std::llround(s * kSec))), 0.0};
  });
  const auto still0 = render([](double) { return BodyMotion{0.0, 0.0}; });
  const auto still30 = render([](double) { return BodyMotion{30.0, 0.0}; });
  // 1.25 x the larger of the still renderings' steps, for the signal and its slope: the bound and
  // its reasoning of tests/sim/audio/test_render.cpp (the gain between the two directions differs
  // by well under 2 dB; the crossfade adds ~|y_old - y_new| / block per sample). A switch of the
  // HRIR between blocks without the crossfade steps the slope by far more.
  // Over the turn (1.0-1.1 s) and a block either side, where the blocks' HRIRs are crossfaded.
  for (int order : {1, 2}) {
    double still = 0;
    for (const auto* s : {&still0, &still30}) {
      still = std::max(
          still, max_step(window(s->first, 0.97, 1.13), window(s->second, 0.97, 1.13), order));
    }
    const double moving =
        max_step(window(turning.first, 0.97, 1.13), window(turning.second, 0.97, 1.13), order);
    EXPECT_GT(moving, 0.0);
    EXPECT_LE(moving, 1.25 * still) << "order " << order;
  }
  // The turn did happen: from 1.2 s the ears hear the still-at-30 rendering (the crossfades have
  // ended on the HRIR of 30 deg, the paths' delays never changed) and not the still-at-0 one,
  // whose delay at each ear differs by ~5 samples (0.36 rad at 500 Hz).
  const auto a0 = window(still0.first, 1.2, 2.0), a30 = window(still30.first, 1.2, 2.0),
             at = window(turning.first, 1.2, 2.0);
  auto rms_diff = [](const std::vector<float>& x, const std::vector<float>& y) {
    double e = 0;
    for (std::size_t i = 0; i < x.size(); ++i) e += (double(x[i]) - y[i]) * (double(x[i]) - y[i]);
    return std::sqrt(e / static_cast<double>(x.size()));
  };
  // 1 %: float rounding apart, the two are the same filter on the same input; 0.25 deg of HRIR
  // refresh slack (RenderOptions::hrir_update_deg) would be ~0.5 % of a 500 Hz tone.
  EXPECT_LT(rms_diff(at, a30), 0.01 * rms(a30));
  EXPECT_GT(rms_diff(a0, a30), 0.1 * rms(a30));
}

TEST(LiveAudio, MotorNoiseFollowsTheReportedTurningRate) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  Talker silent = talker_at(kVoiceA, 0.0);
  silent.speaking = "[]";
  const auto path = tmp.write("scene.yaml", scene_yaml(2.0, "sphere", 0.0, 0, {silent}));
  // 60 deg/s (the motor model's full speed) over 0.5-1.0 s, 30 deg/s over 1.0-1.5 s, then still.
  auto velocity = [](double s) {
    return s >= 0.5 && s < 1.0 ? 60.0 : (s >= 1.0 && s < 1.5 ? 30.0 : 0.0);
  };
  auto yaw = [](double s) {
    return s < 0.5 ? 0.0
                   : (s < 1.0 ? 60.0 * (s - 0.5) : (s < 1.5 ? 30.0 + 30.0 * (s - 1.0) : 45.0));
  };
  auto feed = std::make_shared<BodyYawFeed>();
  feed_trajectory(*feed, 0, 0.0, 2.0, yaw, velocity);
  clock::ManualClock clock(0);
  const Read live = read_all(*open(path, clock, feed, Pace::kFast, 0, 4), 480);
  const MotorNoiseOptions m;  // the levels the renderer uses: at full speed, linear in |rate|
  // 5 %: half the power is Gaussian noise, its RMS over 0.3 s (14400 samples) scatters ~0.5 %.
  EXPECT_NEAR(rms(channel(live.samples, 4, 2, 0.6, 0.9)), m.inner_rms, 0.05 * m.inner_rms);
  EXPECT_NEAR(rms(channel(live.samples, 4, 3, 1.1, 1.4)), 0.5 * m.inner_rms, 0.025 * m.inner_rms);
  EXPECT_NEAR(rms(channel(live.samples, 4, 0, 0.6, 0.9)), m.ear_rms, 0.05 * m.ear_rms);
  // Still before and after: nothing at all (no talker, no room noise).
  EXPECT_EQ(rms(channel(live.samples, 4, 2, 0.0, 0.45)), 0.0);
  EXPECT_EQ(rms(channel(live.samples, 4, 2, 1.6, 2.0)), 0.0);
}

TEST(LiveAudio, SourcesOnOneSceneClockHearTheSameSamples) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  const auto path =
      tmp.write("scene.yaml", scene_yaml(1.5, "sphere", 0.3, 30, {talker_at(kVoiceA, 40.0)}));
  const Nanos start = 10 * kSec;
  auto feed = std::make_shared<BodyYawFeed>();
  feed_trajectory(
      *feed, start, 0.0, 1.5, [](double s) { return 20.0 * s; }, [](double) { return 20.0; });
  // Two nodes, each with its own clock reading the same master time, realtime, given the same
  // start; they read in different block sizes.
  clock::ManualClock clock_a(start), clock_b(start);
  const Read a = read_all(*open(path, clock_a, feed, Pace::kRealtime, start), 480);
  const Read b = read_all(*open(path, clock_b, feed, Pace::kRealtime, start), 1000);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.blocks.front().capture_time_ns, start);
  // Fast pace, one clock: the same again.
  clock::ManualClock clock_c(0);
  EXPECT_EQ(read_all(*open(path, clock_c, feed, Pace::kFast, start), 777).samples, a.samples);
}

TEST(LiveAudio, LateSourceJoinsTheRunningScene) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  const auto path =
      tmp.write("scene.yaml", scene_yaml(1.5, "kemar", 0.3, 30, {talker_at(kVoiceA, -50.0)}));
  const Nanos start = 3 * kSec;
  clock::ManualClock early(start), late(start + kSec / 2);  // the second node comes 0.5 s late
  const Read a = read_all(*open(path, early, nullptr, Pace::kRealtime, start), 480);
  const Read b = read_all(*open(path, late, nullptr, Pace::kRealtime, start), 480);
  ASSERT_EQ(b.blocks.front().first_frame_index, static_cast<std::uint64_t>(kFs / 2));
  EXPECT_EQ(b.blocks.front().capture_time_ns, start + kSec / 2);
  ASSERT_EQ(b.samples.size() + a.samples.size() / 3, a.samples.size());
  // It hears what the first hears from then on: same talker, room and noise; the still body's
  // filters are exact either way, so only float rounding of other block boundaries differs.
  const std::size_t offset = a.samples.size() / 3;
  double diff = 0;
  for (std::size_t i = 0; i < b.samples.size(); ++i)
    diff = std::max(diff, std::abs(double(b.samples[i]) - a.samples[offset + i]));
  EXPECT_LE(diff, 1e-5 * peak(a.samples));
}

TEST(LiveAudio, RealtimePaceOnAManualClockWaitsForEachBlocksEnd) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  const auto path =
      tmp.write("scene.yaml", scene_yaml(1.0, "sphere", 0.0, 0, {talker_at(kVoiceA, 0.0)}));
  clock::ManualClock clock(5 * kSec);
  const auto source = open(path, clock, nullptr, Pace::kRealtime);  // start: the first read
  auto block = source->read(4800);
  ASSERT_TRUE(block);
  EXPECT_EQ(block->capture_time_ns, 5 * kSec);
  EXPECT_EQ(clock.now_ns(), 5 * kSec + 100 * clock::kNanosPerMilli);  // slept to the block's end
  block = source->read(4800);
  EXPECT_EQ(block->capture_time_ns, 5 * kSec + 100 * clock::kNanosPerMilli);
  EXPECT_EQ(clock.now_ns(), 5 * kSec + 200 * clock::kNanosPerMilli);
  // Fast pace never touches the clock.
  clock::ManualClock still(5 * kSec);
  const auto fast = open(path, still, nullptr, Pace::kFast);
  ASSERT_TRUE(fast->read(4800));
  EXPECT_EQ(still.now_ns(), 5 * kSec);
}

// A clock that moves only when the test says so and whose sleep really blocks until then, so a
// test can see a reader waiting.
class SteppedClock final : public clock::Clock {
 public:
  Nanos now_ns() const override {
    const std::lock_guard lock(mutex_);
    return now_;
  }
  void sleep_until_ns(Nanos t) override {
    std::unique_lock lock(mutex_);
    while (now_ < t) {
      sleeping_until_ = t;
      ++sleeps_;
      changed_.notify_all();
      changed_.wait(lock);
    }
    sleeping_until_.reset();
  }
  void set_ns(Nanos t) {
    const std::lock_guard lock(mutex_);
    now_ = t;
    changed_.notify_all();
  }
  // Waits (up to 10 s) until a reader sleeps until `t` for at least the `count`-th time.
  bool await_sleeper(Nanos t, int count) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, 10s, [&] { return sleeping_until_ == t && sleeps_ >= count; });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Nanos now_ = 0;
  std::optional<Nanos> sleeping_until_;
  int sleeps_ = 0;
};

TEST(LiveAudio, RealtimeReadBlocksUntilTheClockReachesTheBlocksEnd) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  const auto path =
      tmp.write("scene.yaml", scene_yaml(1.0, "sphere", 0.0, 0, {talker_at(kVoiceA, 0.0)}));
  SteppedClock clock;
  const auto source = open(path, clock, nullptr, Pace::kRealtime, 0);
  auto reader = std::async(std::launch::async, [&] { return source->read(480); });
  const Nanos end = 10 * clock::kNanosPerMilli;  // 480 frames at 48 kHz
  ASSERT_TRUE(clock.await_sleeper(end, 1)) << "the reader should wait for the block's end";
  EXPECT_EQ(reader.wait_for(0s), std::future_status::timeout);
  clock.set_ns(end - 1);
  ASSERT_TRUE(clock.await_sleeper(end, 2)) << "one nanosecond early: still waiting";
  EXPECT_EQ(reader.wait_for(0s), std::future_status::timeout);
  clock.set_ns(end);
  ASSERT_EQ(reader.wait_for(10s), std::future_status::ready);
  const auto block = reader.get();
  ASSERT_TRUE(block);
  EXPECT_EQ(block->frames(), 480u);
  EXPECT_EQ(block->capture_time_ns, 0);
}

TEST(LiveAudio, EndsAtTheScenesEndWithTwoOrFourChannels) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  const auto path =
      tmp.write("scene.yaml", scene_yaml(0.5, "sphere", 0.0, 0, {talker_at(kVoiceA, 0.0)}));
  clock::ManualClock clock(0);
  const auto two = open(path, clock, nullptr, Pace::kFast, std::nullopt, 2);
  EXPECT_EQ(two->format().channels, 2);
  const Read r = read_all(*two, 5000);
  EXPECT_EQ(r.samples.size(), static_cast<std::size_t>(2 * kFs / 2));  // 0.5 s, 2 channels
  EXPECT_EQ(r.frames.back(), 24000u % 5000u);
  EXPECT_FALSE(two->read(5000).has_value());
  EXPECT_NE(two->describe().find("sim:"), std::string::npos);
  EXPECT_THROW(open(path, clock, nullptr, Pace::kFast, std::nullopt, 3), sources::SourceError);
}

TEST(LiveAudio, BadScenePathIsASourceErrorNamingTheFile) {
  clock::ManualClock clock;
  const std::string missing = "/nonexistent/dir/scene-42.yaml";
  try {
    open(missing, clock, nullptr, Pace::kFast);
    FAIL() << "expected a SourceError";
  } catch (const sources::SourceError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  // A scene file with a mistake: the error names the file and the line.
  testing::TempDir tmp("live");
  const auto bad = tmp.write("bad.yaml", "duration_s: 2\nseed: oops\n");
  try {
    open(bad, clock, nullptr, Pace::kFast);
    FAIL() << "expected a SourceError";
  } catch (const sources::SourceError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
}

TEST(LiveAudio, RegisteredBackendOpensSimInputs) {
  REQUIRE_DATA();
  testing::TempDir tmp("live");
  const auto path =
      tmp.write("scene.yaml", scene_yaml(0.5, "sphere", 0.0, 0, {talker_at(kVoiceA, 0.0)}));
  register_live_audio_source(std::make_shared<BodyYawFeed>());
  EXPECT_TRUE(sources::has_audio_backend(sources::InputUri::Scheme::kSim));
  clock::ManualClock clock;
  const auto source =
      sources::open_audio_source(sources::parse_input_uri("sim:" + path.string()), {}, clock);
  EXPECT_EQ(source->format(), (sources::AudioFormat{kFs, 4}));
  EXPECT_TRUE(source->read(480).has_value());
  EXPECT_THROW(sources::open_audio_source(sources::parse_input_uri("sim:/no/such.yaml"), {}, clock),
               sources::SourceError);
  unregister_live_audio_source();
  EXPECT_FALSE(sources::has_audio_backend(sources::InputUri::Scheme::kSim));
}

}  // namespace
}  // namespace sigtrack::sim

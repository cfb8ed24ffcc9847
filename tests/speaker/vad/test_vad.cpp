// Voice activity detection (speaker/vad): WebRTC's detector and our energy rule against signals
// whose speech and noise spans are known by construction.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "../support/voices.hpp"
#include "sigtrack/speaker/vad.hpp"

namespace sigtrack::speaker {
namespace {

namespace fs = std::filesystem;
constexpr int kRate = 8000;
constexpr int kFrame = kRate / 100;

std::vector<float> noise(std::size_t n, double rms, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<float> d(0.0F, static_cast<float>(rms));
  std::vector<float> x(n);
  for (auto& v : x) v = d(g);
  return x;
}

double dbfs_to_rms(double dbfs) { return std::pow(10.0, dbfs / 20.0); }

TEST(FrameLevel, IsTenLogMeanSquare) {
  std::vector<float> x(80, 0.5F);  // mean square 0.25
  EXPECT_NEAR(frame_level_dbfs(x), 10.0 * std::log10(0.25), 1e-9);
  EXPECT_EQ(frame_level_dbfs(std::vector<float>(80, 0.0F)), -200.0);
}

TEST(Vad, DigitalSilenceIsNeverSpeech) {
  for (auto method : {VadConfig::Method::kWebRtc, VadConfig::Method::kEnergy}) {
    VadConfig c;
    c.method = method;
    VoiceActivityDetector vad(c, kRate);
    const auto labels = vad.label(std::vector<float>(kRate * 2, 0.0F));
    ASSERT_EQ(labels.size(), 200U);
    EXPECT_EQ(std::count(labels.begin(), labels.end(), true), 0);
  }
}

struct Found {
  int loud = 0, loud_found = 0, noise_frames = 0, noise_found = 0;
};

// White noise at noise_dbfs, then a recorded prompt scaled by `gain`, then the noise again. The
// prompt's loud frames (within 25 dB of its loudest) are speech by construction; the noise-only
// frames (after the first half second, in which detectors adapt, and outside a hangover) are not.
Found detect(const VadConfig& c, double noise_dbfs, float gain) {
  const auto files = testing::voice_files(testing::five_voices()[0]);
  EXPECT_FALSE(files.test.empty());
  // The longest of the first 40 held-out prompts (several seconds of running speech).
  fs::path longest;
  for (std::size_t i = 0; i < std::min<std::size_t>(40, files.test.size()); ++i)
    if (longest.empty() ||
        testing::wav_duration_s(files.test[i]) > testing::wav_duration_s(longest))
      longest = files.test[i];
  auto speech = testing::load(longest);
  for (auto& v : speech) v *= gain;
  const std::size_t lead = kRate * 2;  // 2 s of noise first
  auto x = noise(lead + speech.size() + lead, dbfs_to_rms(noise_dbfs), 3);
  for (std::size_t i = 0; i < speech.size(); ++i) x[lead + i] += speech[i];
  VoiceActivityDetector vad(c, kRate);
  const auto labels = vad.label(x);
  double peak = -200.0;
  for (std::size_t i = 0; i + kFrame <= speech.size(); i += kFrame)
    peak = std::max(peak, frame_level_dbfs(std::span<const float>(speech).subspan(i, kFrame)));
  Found f;
  for (std::size_t j = 0; j < labels.size(); ++j) {
    const std::size_t s = j * kFrame;
    if (s >= lead && s + kFrame <= lead + speech.size()) {
      const double level =
          frame_level_dbfs(std::span<const float>(speech).subspan(s - lead, kFrame));
      if (level > peak - 25.0) {
        ++f.loud;
        f.loud_found += labels[j] ? 1 : 0;
      }
    } else if (s >= kRate / 2 && (s + kFrame <= lead || s >= lead + speech.size() + kRate / 2)) {
      ++f.noise_frames;
      f.noise_found += labels[j] ? 1 : 0;
    }
  }
  return f;
}

TEST(Vad, WebRtcFindsRecordedSpeechAndRejectsNoise) {
  VadConfig c;
  c.method = VadConfig::Method::kWebRtc;
  const auto f = detect(c, -40.0, 1.0F);
  ASSERT_GT(f.loud, 50);
  // 90 %: the loud frames are vowels and voiced consonants, clear speech for any detector.
  EXPECT_GE(f.loud_found, 0.9 * f.loud) << f.loud_found << " of " << f.loud;
  // 15 %: white noise at -40 dBFS fooled WebRTC's most aggressive mode in ~7 % of frames when
  // measured (its noise model adapts); twice that is a regression.
  EXPECT_LE(f.noise_found, 0.15 * f.noise_frames) << f.noise_found << " of " << f.noise_frames;
}

TEST(Vad, EnergyRuleFindsRecordedSpeechAndRejectsNoise) {
  const auto f = detect(VadConfig{}, -40.0, 1.0F);
  ASSERT_GT(f.loud, 50);
  EXPECT_GE(f.loud_found, 0.9 * f.loud) << f.loud_found << " of " << f.loud;
  // Steady noise sits at the floor: only the floor's slow rise lets a frame through.
  EXPECT_LE(f.noise_found, 0.05 * f.noise_frames) << f.noise_found << " of " << f.noise_frames;
}

// A robot's capture: the talker near -55 dBFS over a -90 dBFS room (the simulator's levels).
TEST(Vad, EnergyRuleWorksAtTheLevelsOfARobotsCapture) {
  const auto f = detect(VadConfig{}, -90.0, 0.02F);  // the prompt ~34 dB down
  ASSERT_GT(f.loud, 50);
  EXPECT_GE(f.loud_found, 0.9 * f.loud) << f.loud_found << " of " << f.loud;
  EXPECT_EQ(f.noise_found, 0) << "noise at -90 dBFS is below min_level_dbfs";
}

TEST(Vad, WebRtcRefusesRatesItCannotTake) {
  VadConfig webrtc;
  webrtc.method = VadConfig::Method::kWebRtc;
  EXPECT_THROW(VoiceActivityDetector(webrtc, 44100), std::invalid_argument);
  VadConfig energy;
  energy.method = VadConfig::Method::kEnergy;
  EXPECT_NO_THROW(VoiceActivityDetector(energy, 44100));
}

// The energy rule on a tone burst in steady noise: speech from the burst's first frame to
// hangover_ms after its last, to the frame.
TEST(Vad, EnergyRuleHoldsSpeechForTheHangover) {
  VadConfig c;
  c.method = VadConfig::Method::kEnergy;
  c.hangover_ms = 150.0;
  const std::size_t burst_start = kRate, burst_len = kRate * 3 / 10;  // 1.0 s .. 1.3 s
  // A constant-level noise floor: alternating +-a (every frame exactly -50 dBFS).
  std::vector<float> x(kRate * 3);
  const auto a = static_cast<float>(dbfs_to_rms(-50.0));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i % 2 != 0U) ? a : -a;
  for (std::size_t i = 0; i < burst_len; ++i)
    x[burst_start + i] += 0.1F * static_cast<float>(std::sin(2.0 * std::numbers::pi * 440.0 *
                                                             static_cast<double>(i) / kRate));
  VoiceActivityDetector vad(c, kRate);
  const auto labels = vad.label(x);
  const std::size_t first = burst_start / kFrame, last = (burst_start + burst_len) / kFrame - 1;
  const std::size_t hang = 15;  // 150 ms
  for (std::size_t j = 0; j < labels.size(); ++j) {
    const bool expect = j >= first && j <= last + hang;
    EXPECT_EQ(labels[j], expect) << "frame " << j << " (burst " << first << ".." << last << ")";
  }
}

// A sustained step up of the noise is speech only until the floor has risen to within the
// threshold: (step - threshold) / rise seconds, then the hangover.
TEST(Vad, EnergyFloorRisesAtItsRate) {
  VadConfig c;
  c.method = VadConfig::Method::kEnergy;
  c.energy_threshold_db = 10.0;
  c.floor_rise_db_per_s = 4.0;
  c.hangover_ms = 0.0;
  std::vector<float> x(kRate * 8);
  const auto lo = static_cast<float>(dbfs_to_rms(-50.0));
  const auto hi = static_cast<float>(dbfs_to_rms(-30.0));  // a 20 dB step at 1 s
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = ((i % 2 != 0U) ? 1.0F : -1.0F) * (i < kRate ? lo : hi);
  VoiceActivityDetector vad(c, kRate);
  const auto labels = vad.label(x);
  const auto speech = std::count(labels.begin(), labels.end(), true);
  // The floor rises 0.04 dB per frame from -50 dB: the step frames stay > 10 dB above it for
  // (20 - 10) / 4 = 2.5 s = 250 frames (+-1 for where the rise lands).
  EXPECT_NEAR(static_cast<double>(speech), 250.0, 1.0);
  EXPECT_TRUE(labels[100]) << "the step's first frame";
  EXPECT_FALSE(labels[99]);
}

TEST(VadConfig, ReadsItsKeysAndRefusesAnUnknownMethod) {
  auto doc = config::load_config_string(
      "vad:\n  method: energy\n  hangover_ms: 80\n  webrtc_likelihood: low\n", "speaker.yaml");
  const auto c = load_vad_config(doc.root().section("vad"));
  EXPECT_EQ(c.method, VadConfig::Method::kEnergy);
  EXPECT_EQ(c.hangover_ms, 80.0);
  EXPECT_EQ(c.webrtc_likelihood, VadConfig::Likelihood::kLow);
  auto bad = config::load_config_string("vad:\n  method: neural\n", "speaker.yaml");
  try {
    (void)load_vad_config(bad.root().section("vad"));
    FAIL() << "accepted method: neural";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "vad.method");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("webrtc"));
  }
}

}  // namespace
}  // namespace sigtrack::speaker

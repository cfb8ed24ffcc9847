// Speaker identification of the same held-out speech rendered through the simulator (issue 6,
// "Accuracy"): each voice at its own place in a reverberant room, heard by the KEMAR dummy head
// (measured HRIRs), with noise at 10 dB SNR, through the whole streaming pipeline (48 kHz ears ->
// resampling -> VAD -> features -> 2 s windows), with models trained on the clean first
// 5 minutes. Renders are made once per test program and kept in memory.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/trained_models.hpp"
#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"
#include "sigtrack/speaker/speaker_pipeline.hpp"
#include "sigtrack/speaker/vad.hpp"

namespace sigtrack::speaker {
namespace {

using testing::five_voices;
using testing::TrainedModels;

constexpr int kRate = 48000;
constexpr double kSecondsPerVoice = 40.0;  // 5 x 40 s: a few minutes in all
constexpr double kSnrDb = 10.0;

// Where each voice stands (azimuth, head frame) and how far.
constexpr double kAzimuthDeg[] = {-60.0, -25.0, 0.0, 30.0, 70.0};
constexpr double kDistanceM = 1.5;

struct Render {
  sim::StereoSignal ears;
  double speech_rms = 0.0;
  double noise_rms = 0.0;
};

// Active speech level: the RMS over the 10 ms frames within 40 dB of the loudest (pauses out).
double active_rms(const std::vector<float>& x) {
  std::vector<double> levels;
  for (std::size_t i = 0; i + 480 <= x.size(); i += 480)
    levels.push_back(frame_level_dbfs(std::span<const float>(x).subspan(i, 480)));
  const double peak = *std::max_element(levels.begin(), levels.end());
  double sum = 0.0;
  int n = 0;
  for (const double l : levels)
    if (l > peak - 40.0) {
      sum += std::pow(10.0, l / 10.0);
      ++n;
    }
  return std::sqrt(sum / n);
}

const Render& render(std::size_t v) {
  static std::map<std::size_t, Render> cache;
  static std::mutex mu;
  std::lock_guard lock(mu);
  if (auto it = cache.find(v); it != cache.end()) return it->second;
  const auto t0 = std::chrono::steady_clock::now();
  static const sim::SofaHrirSet kemar(sim::kKemarSofaPath, kRate);
  // Held-out speech: the voice's test files from the first on, kSecondsPerVoice of them.
  const auto files = testing::voice_files(five_voices()[v]);
  std::vector<float> mono;
  for (const auto& f : files.test) {
    const auto x = testing::load(f, kRate);
    mono.insert(mono.end(), x.begin(), x.end());
    if (static_cast<double>(mono.size()) >= kSecondsPerVoice * kRate) break;
  }
  sim::RenderOptions o;
  o.room = sim::ShoeboxRoom{};  // 6 x 5 x 3 m, RT60 0.4 s (sim/audio defaults)
  o.seed = 100 + v;
  const sim::SourceState at{kAzimuthDeg[v], 0.0, kDistanceM};
  Render r;
  r.ears = sim::render_source(
      mono, [&](double) { return at; }, kemar, o);
  r.speech_rms = 0.5 * (active_rms(r.ears.left) + active_rms(r.ears.right));
  // 10 dB SNR in the band the features use: white noise puts 4/24 of its power below 4 kHz,
  // where all of this (8 kHz) speech is, so the full-band noise is sqrt(6) times stronger.
  r.noise_rms = r.speech_rms / std::pow(10.0, kSnrDb / 20.0) * std::sqrt(kRate / 2.0 / 4000.0);
  sim::add_background_noise(r.ears, r.noise_rms, 200 + v);
  std::printf(
      "[render] %s at %.0f deg: %.1f s, speech %.1f dBFS, noise %.1f dBFS (full band), "
      "%.1f s to render\n",
      five_voices()[v].name.c_str(), kAzimuthDeg[v], static_cast<double>(mono.size()) / kRate,
      20.0 * std::log10(r.speech_rms), 20.0 * std::log10(r.noise_rms), testing::seconds_since(t0));
  return cache.emplace(v, std::move(r)).first->second;
}

struct Score {
  int events = 0;
  int correct = 0;
  int unknown = 0;
  double accuracy() const { return events > 0 ? static_cast<double>(correct) / events : 0.0; }
};

// The rendered ears through the pipeline; a decision counts when its window is full.
Score identify_rendered(double window_ms) {
  auto& m = TrainedModels::get();
  SpeakerConfig cfg = m.config();
  cfg.identification.window_ms = window_ms;
  cfg.identification.min_voiced_ms = std::min(cfg.identification.min_voiced_ms, window_ms);
  const auto& db = m.database();
  Score all;
  for (std::size_t v = 0; v < five_voices().size(); ++v) {
    const auto& r = render(v);
    SpeakerPipeline p(cfg, db, {kRate, 2});
    std::vector<v1::SpeakerEvent> events;
    const std::size_t block = kRate / 50;
    for (std::size_t i = 0; i < r.ears.left.size(); i += block) {
      sources::AudioBlock b;
      b.format = {kRate, 2};
      b.first_frame_index = i;
      b.capture_time_ns = sources::frame_offset_ns(i, kRate);
      const std::size_t n = std::min(block, r.ears.left.size() - i);
      for (std::size_t k = 0; k < n; ++k) {
        b.samples.push_back(r.ears.left[i + k]);
        b.samples.push_back(r.ears.right[i + k]);
      }
      p.process(b, events);
    }
    p.finish(events);
    Score s;
    for (const auto& e : events) {
      if (e.voiced_ms() < window_ms - 1.0) continue;
      ++s.events;
      s.unknown += e.unknown() ? 1 : 0;
      for (const auto& h : e.speakers())
        if (h.name() != kUnknownSpeaker) {
          s.correct += h.name() == five_voices()[v].name ? 1 : 0;
          break;
        }
    }
    std::printf("[simulated %.0f ms] %-10s %4d decisions, %.2f %% correct, %d unknown\n", window_ms,
                five_voices()[v].name.c_str(), s.events, 100.0 * s.accuracy(), s.unknown);
    all.events += s.events;
    all.correct += s.correct;
    all.unknown += s.unknown;
  }
  std::printf("[simulated %.0f ms] all        %4d decisions, %.2f %% correct, %d unknown\n",
              window_ms, all.events, 100.0 * all.accuracy(), all.unknown);
  return all;
}

// Issue 6: >= 90 % on 2 s windows of the rendered speech (the bound). Measured 93.9 %
// (919 decisions) with the shipped config: models trained on the clean material and one copy of
// it in simulated rooms (enrolment.augmentation: synthetic exponential-decay impulse responses
// and white noise, conditions drawn at random, never this render's room); 86.8 % without.
TEST(SpeakerSimulated, TwoSecondWindowsInARoomAtTenDecibels) {
  const auto s = identify_rendered(2000.0);
  ASSERT_GT(s.events, 300);  // ~5 decisions a second over a few minutes of speech
  EXPECT_GE(s.accuracy(), 0.90);
}

// Not a target of the issue; reported to see 1 s in the room (measured 85.6 %, 73.3 % without
// the simulated rooms in training). The bound is the figure less a few points for changes
// elsewhere (the simulator, resampling) that move it.
TEST(SpeakerSimulated, OneSecondWindowsInARoomAtTenDecibels) {
  const auto s = identify_rendered(1000.0);
  ASSERT_GT(s.events, 300);
  EXPECT_GE(s.accuracy(), 0.80);
}

}  // namespace
}  // namespace sigtrack::speaker

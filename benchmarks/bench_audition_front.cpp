// Real-time factor of the Audition front end (issue 4, steps 1-4) on one core: 60 s of 48 kHz
// stereo with two talkers at once (Debian's Asterisk prompts: Allison and Carlo, each with its own
// interaural delay) and white noise 30 dB down, fed in 20 ms blocks through the STFT (4096
// points, 30 ms hop), peaks over the adaptive floor, harmonic grouping and F0 tracks, and (in the
// second benchmark) separation of every voiced track by inverse FFT. "x_realtime" = seconds of
// audio per second of CPU; issue 4 aims at >= 200 for the whole node.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sigtrack/audition/f0_tracks.hpp"
#include "sigtrack/audition/peaks.hpp"
#include "sigtrack/audition/separation.hpp"
#include "sigtrack/audition/stft.hpp"
#include "sigtrack/sim/voice.hpp"

namespace {

using namespace sigtrack::audition;

constexpr double kSeconds = 60.0;
constexpr int kRate = 48000;
constexpr std::size_t kBlockFrames = 960;  // 20 ms, as a capture device delivers them

// Two voices at once: Allison with the right ear 0.3 ms late, Carlo 0.2 ms early, noise 30 dB
// below the louder voice's RMS.
const std::vector<float>& mixture() {
  static const std::vector<float> stereo = [] {
    const auto a = sigtrack::sim::load_voice(sigtrack::sim::kAsteriskEnVoiceDir, kSeconds);
    const auto b = sigtrack::sim::load_voice("/usr/share/asterisk/sounds/it_IT_m_Carlo", kSeconds);
    const std::size_t n = std::min(a.size(), b.size());
    double power = 0.0;
    for (std::size_t i = 0; i < n; ++i) power += static_cast<double>(a[i]) * a[i];
    const double sigma = std::sqrt(power / static_cast<double>(n)) * std::pow(10.0, -30.0 / 20.0);
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0.0, sigma);
    const std::size_t da = 14;  // 0.29 ms
    const std::size_t db = 10;  // 0.21 ms
    std::vector<float> out(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const double left = a[i] + (i >= db ? b[i - db] : 0.0F);
      const double right = (i >= da ? a[i - da] : 0.0F) + b[i];
      out[2 * i] = static_cast<float>(left + noise(rng));
      out[2 * i + 1] = static_cast<float>(right + noise(rng));
    }
    return out;
  }();
  return stereo;
}

void run_front_end(benchmark::State& state, bool separate) {
  const std::vector<float>& x = mixture();
  const std::size_t frames = x.size() / 2;
  const SpectrumConfig spectrum;
  const HarmonicsConfig harmonics;
  std::size_t voiced = 0;
  std::size_t separated = 0;
  for (auto _ : state) {
    Stft stft(spectrum.stft);
    PeakDetector detector(spectrum);
    HarmonicTracker tracker(harmonics, stft.frame_period_s());
    HarmonicSeparator separator(stft, harmonics.separation);
    PeakFrame peaks;
    std::vector<F0TrackUpdate> chosen;
    voiced = 0;
    separated = 0;
    for (std::size_t pos = 0; pos < frames; pos += kBlockFrames) {
      const std::size_t n = std::min(kBlockFrames, frames - pos);
      stft.push(sigtrack::sources::frame_offset_ns(pos, kRate),
                std::span<const float>(x.data() + 2 * pos, 2 * n), [&](const StftFrame& f) {
                  detector.process(f, peaks);
                  auto updates = tracker.process(peaks);
                  chosen.clear();
                  for (auto& u : updates) {
                    if (u.voiced) chosen.push_back(std::move(u));
                  }
                  voiced += chosen.size();
                  if (separate) separated += separator.process(f, chosen).size();
                });
    }
    benchmark::DoNotOptimize(voiced);
    benchmark::DoNotOptimize(separated);
  }
  state.counters["x_realtime"] = benchmark::Counter(
      kSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["voiced_per_s"] = static_cast<double>(voiced) / kSeconds;
}

void BM_FrontEndPeaksAndTracks(benchmark::State& state) { run_front_end(state, false); }
void BM_FrontEndWithSeparation(benchmark::State& state) { run_front_end(state, true); }

BENCHMARK(BM_FrontEndPeaksAndTracks)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FrontEndWithSeparation)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

// Localizations per second for one 10-harmonic group (F0 200 Hz: 200..2000 Hz, 7 harmonics in
// the IPD band below 1.5 kHz, 4 in the IID band 1.5-3 kHz) over 37 hypotheses (5 deg in +-90),
// on one core (the localizer is single-threaded): the paper's method with each head model, and
// the GCC-PHAT baseline on the same 10 bins and on every bin of a 2048-point STFT in 90 Hz-3 kHz.
// Head models are built once, outside the timed loop. "loc_per_s" = localizations per second.
#include <benchmark/benchmark.h>

#include <complex>
#include <memory>
#include <vector>

#include "sigtrack/audition/interaural_model.hpp"
#include "sigtrack/audition/localizer.hpp"

namespace {

using namespace sigtrack::audition;

constexpr double kF0_hz = 200.0;
constexpr int kHarmonics = 10;
constexpr double kSourceAzimuth_deg = 35.0;

std::shared_ptr<const InterauralModel> model(HeadModelKind kind) {
  LocalizationConfig cfg;
  cfg.head.kind = kind;
  return make_interaural_model(cfg);
}

// Evidence of a source at kSourceAzimuth_deg rendered with the sphere (any model would do).
std::vector<InterauralBin> bins(const std::vector<double>& frequencies_hz) {
  static const auto sphere = model(HeadModelKind::kSphere);
  std::vector<InterauralBin> out;
  for (double f : frequencies_hz) {
    const double iid = sphere->iid_db(kSourceAzimuth_deg, f);
    out.push_back({f, std::polar(1.0, sphere->ipd_rad(kSourceAzimuth_deg, f)),
                   std::pow(10.0, iid / 20.0), std::pow(10.0, -iid / 20.0), 1});
  }
  return out;
}

std::vector<double> harmonic_frequencies() {
  std::vector<double> f;
  for (int n = 1; n <= kHarmonics; ++n) f.push_back(kF0_hz * n);
  return f;
}

std::vector<double> stft_frequencies() {
  std::vector<double> f;
  const double df = 48000.0 / 2048.0;
  for (int k = 1; k * df <= 3000.0; ++k) {
    if (k * df >= 90.0) f.push_back(k * df);
  }
  return f;
}

void run(benchmark::State& state, const Localizer& loc, const std::vector<InterauralBin>& b) {
  for (auto _ : state) {
    LocalizationResult r = loc.localize(b);
    benchmark::DoNotOptimize(r.n_best.data());
  }
  state.counters["loc_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bins"] = static_cast<double>(b.size());
}

void BM_Paper(benchmark::State& state) {
  const auto kind = static_cast<HeadModelKind>(state.range(0));
  const PaperLocalizer loc(LocalizationConfig{}, model(kind));
  run(state, loc, bins(harmonic_frequencies()));
}
void BM_GccPhatHarmonics(benchmark::State& state) {
  const auto kind = static_cast<HeadModelKind>(state.range(0));
  const GccPhatLocalizer loc(LocalizationConfig{}, model(kind));
  run(state, loc, bins(harmonic_frequencies()));
}
void BM_GccPhatStftBand(benchmark::State& state) {
  const auto kind = static_cast<HeadModelKind>(state.range(0));
  const GccPhatLocalizer loc(LocalizationConfig{}, model(kind));
  run(state, loc, bins(stft_frequencies()));
}

// Arguments: the head model (0 epipolar, 2 sphere table, 3 KEMAR SOFA table).
void head_models(benchmark::internal::Benchmark* b) {
  b->ArgName("head")
      ->Arg(static_cast<int>(HeadModelKind::kEpipolar))
      ->Arg(static_cast<int>(HeadModelKind::kSphere))
      ->Arg(static_cast<int>(HeadModelKind::kSofa));
}

BENCHMARK(BM_Paper)->Apply(head_models);
BENCHMARK(BM_GccPhatHarmonics)->Apply(head_models);
BENCHMARK(BM_GccPhatStftBand)->Apply(head_models);

}  // namespace

BENCHMARK_MAIN();

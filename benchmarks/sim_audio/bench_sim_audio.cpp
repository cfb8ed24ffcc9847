// Real-time factor of the binaural renderer: 20 s of one talker (recorded Asterisk voice) walking
// across the front, direct path + 24 image sources (order <= 2) + late tail + background noise,
// on one core (the renderer is single-threaded). "x_realtime" = seconds of audio per second of
// CPU; issue 3 wants >= 10.
#include <benchmark/benchmark.h>

#include <memory>

#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"
#include "sigtrack/sim/voice.hpp"

namespace {

using namespace sigtrack::sim;

constexpr double kSeconds = 20.0;

const std::vector<float>& voice() {
  static const std::vector<float> v = load_voice(kAsteriskEnVoiceDir, kSeconds);
  return v;
}

void render(benchmark::State& state, const HrirSet& hrirs, int order) {
  RenderOptions options;
  ShoeboxRoom room;
  room.rt60_s = 0.5;
  room.max_reflection_order = order;
  room.head_yaw_deg_at = [](double t) { return 5.0 * t; };  // the body turns too
  options.room = room;
  options.background_noise_rms = 0.003;
  const auto direction = [](double t) { return SourceState{-60.0 + 6.0 * t, 0.0, 1.5 + 0.05 * t}; };
  const auto& v = voice();
  for (auto _ : state) {
    auto out = render_binaural(v, direction, hrirs, options);
    benchmark::DoNotOptimize(out.left.data());
    benchmark::ClobberMemory();
  }
  state.counters["x_realtime"] = benchmark::Counter(
      kSeconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["paths"] = order == 0 ? 1 : (order == 1 ? 7 : 25);
}

void BM_RenderKemar(benchmark::State& state) {
  static const SofaHrirSet kemar;
  render(state, kemar, static_cast<int>(state.range(0)));
}
void BM_RenderSphere(benchmark::State& state) {
  static const SphereHrirSet sphere;
  render(state, sphere, static_cast<int>(state.range(0)));
}

BENCHMARK(BM_RenderKemar)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_RenderSphere)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();

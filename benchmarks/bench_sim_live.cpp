// Real-time factor of the live simulator's audio source (sim/live): the bundled paper-2 scene
// (two talkers, KEMAR HRIRs, a 6 x 5 x 2.7 m room with RT60 0.4 s: direct path + 24 image sources
// per talker, late tails, background and motor noise), 4 channels, read in 10 ms blocks at
// Pace::kFast on one core (the renderer is single-threaded). "x_realtime" = seconds of audio per
// second of CPU time (as bench_sim_audio; the wall time is printed too): a live node needs > 1,
// issue 3 wants >= 10 per modality.
//   BM_LiveAudioStream/0: open loop (the scene's own body-yaw key-frames).
//   BM_LiveAudioStream/1: closed loop, the feed's body turning all the time (+-40 deg at 0.1 Hz,
//     up to 25 deg/s: the direct paths' HRIRs are refreshed on most blocks, the images' every few).
//   BM_LiveAudioOpen: what opening costs (voices, late tails and noise for the whole scene).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sim/live_audio_source.hpp"

namespace {

using namespace sigtrack;

const std::string kScene = std::string(SIGTRACK_SCENES_DIR) + "/paper2-two-speakers.yaml";

std::shared_ptr<sim::BodyYawFeed> turning_feed(double seconds) {
  sim::BodyYawFeedOptions o;
  o.max_samples = static_cast<std::size_t>(seconds * 10) + 10;
  auto feed = std::make_shared<sim::BodyYawFeed>(o);
  const double w = 2.0 * std::numbers::pi * 0.1;
  for (int k = 0; k <= static_cast<int>(seconds * 10); ++k) {  // the 100 ms motor cycle
    const double t = k / 10.0;
    // yaw 40 sin(w t) deg, so its velocity is 40 w cos(w t) deg/s.
    feed->update(
        {k * 100 * clock::kNanosPerMilli, 40.0 * std::sin(w * t), 40.0 * w * std::cos(w * t)});
  }
  return feed;
}

std::unique_ptr<sources::AudioSource> open(std::shared_ptr<const sim::BodyYawFeed> feed,
                                           clock::Clock& clock) {
  sources::AudioSourceOptions o;
  o.pace = sources::Pace::kFast;
  o.start_time_ns = 0;
  return sim::open_live_audio_source(sources::parse_input_uri("sim:" + kScene), o, clock,
                                     std::move(feed));
}

void BM_LiveAudioStream(benchmark::State& state) {
  clock::ManualClock clock;
  const auto feed = state.range(0) == 1 ? turning_feed(25.0) : nullptr;
  double seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto source = open(feed, clock);
    state.ResumeTiming();
    std::size_t frames = 0;
    while (auto block = source->read(480)) {
      frames += block->frames();
      benchmark::DoNotOptimize(block->samples.data());
    }
    seconds += static_cast<double>(frames) / source->format().sample_rate_hz;
  }
  state.counters["x_realtime"] = benchmark::Counter(seconds, benchmark::Counter::kIsRate);
}

void BM_LiveAudioOpen(benchmark::State& state) {
  clock::ManualClock clock;
  for (auto _ : state) {
    auto source = open(nullptr, clock);
    benchmark::DoNotOptimize(source.get());
  }
}

BENCHMARK(BM_LiveAudioStream)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_LiveAudioOpen)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();

// The Audition pipeline (audition/pipeline, issue 4 "Speed") on one core: the cost of
// AuditionPipeline::process per block of one cycle (hop) of 48 kHz stereo, and the latency from a
// frame's last sample to its sound event. Input: 10 s of two talkers speaking at once (recorded
// speech, Allison at -40 deg and Carlo at +30 deg) rendered with KEMAR in a room of RT60 0.2 s with
// background noise, rendered once before timing. Config: config/sound.yaml with the papers'
// defaults, head model and method as named in each benchmark.
//
//   BM_Process/<method>_<head>   time per process() call of one hop; x_realtime = audio seconds
//                                processed per wall second (one core)
//   BM_Latency/<method>_<head>   over the whole clip fed in blocks that end where frames end,
//                                for every event: (audio time from the frame's last sample to
//                                the end of the block that gave the event out: the pipeline's
//                                own wait, 0 if it answers at once) + (the wall time of that
//                                process() call). Counters in microseconds: p50_us, p99_us,
//                                max_us; the call alone: call_wall_p99_us, and its thread CPU
//                                time call_cpu_p50_us / call_cpu_p99_us (without the waits of a
//                                machine shared with other work). Apart: events given out by the
//                                block that completed their frame (at_once_p99_us) and events
//                                the voicing gate held back until their track passed it
//                                (voicing.hold_back_ms; held_p50_us, held_p99_us, held_share).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sigtrack/audition/audition_pipeline.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"
#include "sigtrack/sim/voice.hpp"

namespace {

using namespace sigtrack;

constexpr int kFs = 48000;
constexpr double kClipS = 10.0;

// Interleaved stereo: two talkers at once through KEMAR and a room, plus background noise.
const std::vector<float>& clip() {
  static const std::vector<float> interleaved = [] {
    const sim::SofaHrirSet kemar(sim::kKemarSofaPath, kFs);
    sim::RenderOptions ro;
    sim::ShoeboxRoom room;
    room.rt60_s = 0.2;
    ro.room = room;
    sim::StereoSignal sum;
    const struct {
      const char* voice;
      double azimuth_deg;
    } talkers[] = {{"/usr/share/asterisk/sounds/en_US_f_Allison", -40.0},
                   {"/usr/share/asterisk/sounds/it_IT_m_Carlo", 30.0}};
    for (const auto& t : talkers) {
      const auto mono = sim::load_voice(t.voice, kClipS, 40, kFs);
      const auto ears = sim::render_source(
          mono,
          [az = t.azimuth_deg](double) {
            return sim::SourceState{az, 0.0, 1.5};
          },
          kemar, ro);
      if (sum.left.empty()) {
        sum = ears;
      } else {
        for (std::size_t i = 0; i < sum.left.size(); ++i) {
          sum.left[i] += ears.left[i];
          sum.right[i] += ears.right[i];
        }
      }
    }
    sim::add_background_noise(sum, 3e-3, 1);
    std::vector<float> out(sum.left.size() * 2);
    for (std::size_t i = 0; i < sum.left.size(); ++i) {
      out[2 * i] = sum.left[i];
      out[2 * i + 1] = sum.right[i];
    }
    return out;
  }();
  return interleaved;
}

audition::AuditionConfig config(const std::string& method, const std::string& head_model) {
  const std::filesystem::path file = std::filesystem::path(SIGTRACK_CONFIG_DIR) / "sound.yaml";
  auto doc = config::load_config_file(file);
  doc.apply_override("audition.localization.method", method);
  doc.apply_override("audition.localization.head_model", head_model);
  const auto root = doc.root();
  const double cycle_ms = root.section("node").required<double>("cycle_ms");
  return audition::load_audition_config(root.section("audition"), cycle_ms, file.parent_path());
}

// One hop of the clip starting at frame `first` (wrapping round), stamped as a continuous stream.
sources::AudioBlock block_at(std::uint64_t first, std::size_t frames) {
  const auto& x = clip();
  const std::size_t clip_frames = x.size() / 2;
  sources::AudioBlock b;
  b.format = {kFs, 2};
  b.first_frame_index = first;
  b.capture_time_ns = sources::frame_offset_ns(first, kFs);
  b.samples.resize(frames * 2);
  for (std::size_t i = 0; i < frames; ++i) {
    const std::size_t j = (first + i) % clip_frames;
    b.samples[2 * i] = x[2 * j];
    b.samples[2 * i + 1] = x[2 * j + 1];
  }
  return b;
}

void BM_Process(benchmark::State& state, const std::string& method, const std::string& head) {
  audition::AuditionPipeline pipeline(config(method, head), {kFs, 2});
  const auto hop = static_cast<std::size_t>(pipeline.hop_samples());
  // The blocks are made before timing: only process() is measured.
  const std::size_t clip_blocks = clip().size() / 2 / hop;
  std::vector<sources::AudioBlock> blocks;
  std::uint64_t next = 0;
  for (std::size_t i = 0; i < clip_blocks; ++i, next += hop) blocks.push_back(block_at(next, hop));
  std::vector<v1::SoundEvent> events;
  std::size_t i = 0;
  std::uint64_t n_events = 0;
  for (auto _ : state) {
    if (i == blocks.size()) {  // the next lap: the same audio, later capture times
      state.PauseTiming();
      for (auto& b : blocks) {
        b.first_frame_index += clip_blocks * hop;
        b.capture_time_ns = sources::frame_offset_ns(b.first_frame_index, kFs);
      }
      i = 0;
      state.ResumeTiming();
    }
    events.clear();
    pipeline.process(blocks[i++], events);
    n_events += events.size();
    benchmark::DoNotOptimize(events.data());
  }
  const double hop_s = static_cast<double>(hop) / kFs;
  state.counters["x_realtime"] =
      benchmark::Counter(hop_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["events_per_block"] =
      benchmark::Counter(static_cast<double>(n_events), benchmark::Counter::kAvgIterations);
  state.counters["hop_ms"] = 1e3 * hop_s;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size() - 1)))];
}

// This thread's CPU time: what process() itself costs, without the waits of a loaded machine.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

void BM_Latency(benchmark::State& state, const std::string& method, const std::string& head) {
  std::vector<double> total_us, wall_us, cpu_us, at_once_us, held_us;
  std::uint64_t n_events = 0;
  for (auto _ : state) {
    state.PauseTiming();
    audition::AuditionPipeline pipeline(config(method, head), {kFs, 2});
    const auto hop = static_cast<std::size_t>(pipeline.hop_samples());
    const auto frame = static_cast<std::size_t>(pipeline.frame_samples());
    // Blocks that end where frames end (the first is one frame, then one hop each), as a capture
    // device delivering exactly when a frame completes: then any wait beyond the call itself is
    // the pipeline's own (events of a frame given out only with later frames).
    std::vector<sources::AudioBlock> blocks;
    blocks.push_back(block_at(0, frame));
    for (std::uint64_t f = frame; f + hop <= clip().size() / 2; f += hop)
      blocks.push_back(block_at(f, hop));
    state.ResumeTiming();
    std::vector<v1::SoundEvent> events;
    for (const auto& b : blocks) {
      events.clear();
      const double c0 = thread_cpu_us();
      const auto t0 = std::chrono::steady_clock::now();
      pipeline.process(b, events);
      const double call_us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      const double call_cpu_us = thread_cpu_us() - c0;
      const double block_end_us =
          static_cast<double>(b.capture_time_ns + sources::frame_offset_ns(b.frames(), kFs)) / 1e3;
      for (const auto& e : events) {
        // The event's frame: frame_samples from its capture time (its first sample).
        const double frame_end_us = static_cast<double>(e.header().capture_time_ns()) / 1e3 +
                                    1e6 * static_cast<double>(frame) / kFs;
        const double wait_us = std::max(0.0, block_end_us - frame_end_us);
        total_us.push_back(wait_us + call_us);
        // Within a microsecond of its frame's end: given out by the block that completed it.
        (wait_us < 1.0 ? at_once_us : held_us).push_back(wait_us + call_us);
        wall_us.push_back(call_us);
        cpu_us.push_back(call_cpu_us);
        ++n_events;
      }
    }
  }
  state.counters["events"] = static_cast<double>(n_events);
  state.counters["p50_us"] = percentile(total_us, 0.50);
  state.counters["p99_us"] = percentile(total_us, 0.99);
  state.counters["max_us"] = percentile(total_us, 1.0);
  state.counters["at_once_p99_us"] = percentile(at_once_us, 0.99);
  state.counters["held_p50_us"] = percentile(held_us, 0.50);
  state.counters["held_p99_us"] = percentile(held_us, 0.99);
  state.counters["held_share"] =
      total_us.empty() ? 0.0
                       : static_cast<double>(held_us.size()) / static_cast<double>(total_us.size());
  state.counters["call_wall_p99_us"] = percentile(wall_us, 0.99);
  state.counters["call_cpu_p50_us"] = percentile(cpu_us, 0.50);
  state.counters["call_cpu_p99_us"] = percentile(cpu_us, 0.99);
  state.counters["x_realtime"] =
      benchmark::Counter(kClipS, benchmark::Counter::kIsIterationInvariantRate);
}

// The default (harmonic steered response, sphere), the paper's method and the baseline with the
// head models a robot would use: the papers' epipolar geometry, the rigid sphere and measured
// KEMAR transfer functions.
BENCHMARK_CAPTURE(BM_Process, harmonic_srp_sphere, std::string("harmonic_srp"),
                  std::string("sphere"))
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Process, paper_epipolar, std::string("paper"), std::string("epipolar"))
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Process, paper_sphere, std::string("paper"), std::string("sphere"))
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Process, paper_sofa, std::string("paper"), std::string("sofa"))
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Process, gcc_phat_sphere, std::string("gcc_phat"), std::string("sphere"))
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Latency, harmonic_srp_sphere, std::string("harmonic_srp"),
                  std::string("sphere"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Latency, paper_sphere, std::string("paper"), std::string("sphere"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Latency, paper_sofa, std::string("paper"), std::string("sofa"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Latency, gcc_phat_sphere, std::string("gcc_phat"), std::string("sphere"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

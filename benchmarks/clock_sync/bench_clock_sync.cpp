// Clock-sync error under jitter, and the cost of ClockSyncEstimator::add_sample.
//
// Part 1 (a table, simulated time): a client clock offset by -3.7 s and drifting +-200 ppm syncs
// to a master over a link with independent one-way delays uniform in 0-20 ms (the link),
// one request every 100, 50 or 20 ms, or by the default ClockSyncSchedule (20 ms until synced,
// then 50 ms: "sched"). For many seeds it prints the error |to_master(local now) - true master
// now| after 5, 10 and 60 s (p50 / p95 / p99 / max), the drift error, how often the reported
// uncertainty covered the true error, and the median reported uncertainty.
// Part 2 (Google Benchmark): CPU time per add_sample with a full window, and per to_master.
// Numbers only; nothing here asserts timing. Usage: bench_clock_sync [--seeds=N] [gbench flags]

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "sigtrack/clock/clock_sync.hpp"
#include "sigtrack/clock/skewed_clock.hpp"
#include "sigtrack/clock/sync_simulation.hpp"

namespace {

using namespace sigtrack::clock;

constexpr Nanos kRequestIntervalNs = 50 * kNanosPerMilli;  // the default synced interval

struct RunResult {
  double error_ms = 0.0;
  double drift_error_ppm = 0.0;
  double uncertainty_ms = 0.0;
  bool covered = false;
};

struct Percentiles {
  double p50, p95, p99, max;
};

Percentiles percentiles(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
  };
  return {at(0.5), at(0.95), at(0.99), v.back()};
}

// Runs one seed and reports the state at each of check_times_s (seconds of simulated time).
// interval_ns 0: the default ClockSyncSchedule.
std::vector<RunResult> run(std::uint64_t seed, double drift_ppm, Nanos interval_ns,
                           std::size_t window_samples, const std::vector<double>& check_times_s) {
  const Nanos start = 1000 * kNanosPerSecond;
  ManualClock truth(start);
  SkewedClock master(truth, 0, 0.0);
  SkewedClock client(truth, -3'700'000'000, drift_ppm);
  ClockSyncConfig config;
  config.window_samples = window_samples;
  ClockSyncEstimator estimator(client, config);
  SimulatedTimeSyncLink link(truth, master, client, SimulatedLinkConfig{}, seed);

  const ClockSyncSchedule schedule;
  std::vector<SimulatedExchange> in_flight;
  std::vector<RunResult> results;
  Nanos next_send = start;
  for (double check_s : check_times_s) {
    const Nanos until = start + static_cast<Nanos>(check_s * 1e9);
    for (;;) {
      auto first = std::min_element(in_flight.begin(), in_flight.end(), [](auto& a, auto& b) {
        return a.true_arrival_ns < b.true_arrival_ns;
      });
      const Nanos next_arrival = first == in_flight.end() ? until + 1 : first->true_arrival_ns;
      if (next_send <= next_arrival && next_send <= until) {
        in_flight.push_back(link.exchange(next_send));
        // Whether it is synced is asked at the send time, as the runtime would.
        next_send += interval_ns > 0 ? interval_ns : schedule.interval_ns(estimator.synced());
      } else if (next_arrival <= until) {
        estimator.add_sample(first->sample);
        in_flight.erase(first);
      } else {
        break;
      }
    }
    truth.set_ns(until);
    const Nanos local = client.now_ns();
    const double error_ns = static_cast<double>(estimator.to_master(local) - master.now_ns());
    RunResult r;
    r.error_ms = std::abs(error_ns) / 1e6;
    r.drift_error_ppm = std::abs(estimator.estimate().drift_ppm - drift_ppm);
    r.uncertainty_ms = estimator.uncertainty_ms_at(local);
    r.covered = r.error_ms <= r.uncertainty_ms;
    results.push_back(r);
  }
  return results;
}

void print_accuracy_table(int seeds) {
  const std::vector<double> checks{5.0, 10.0, 60.0};
  std::printf("clock-sync error |to_master(local now) - true master now|: client offset -3.7 s,\n");
  std::printf("link delay uniform 0-20 ms each way (independent), %d seeds per row, simulated\n",
              seeds);
  std::printf(
      "time (1 thread). drift_err = |estimated - true drift|; covered = error <= reported\n");
  std::printf("uncertainty; unc_p50 = median reported uncertainty.\n\n");
  std::printf("%9s %8s %6s %5s %8s %8s %8s %8s %10s %10s %8s %8s\n", "drift_ppm", "every_ms",
              "window", "after", "p50_ms", "p95_ms", "p99_ms", "max_ms", "drift_p95", "drift_max",
              "covered", "unc_p50");
  struct Row {
    double drift;
    Nanos interval;
    std::size_t window;
  };
  const ClockSyncConfig defaults;
  const std::vector<Row> rows{{200.0, 0, defaults.window_samples},
                              {200.0, 100 * kNanosPerMilli, defaults.window_samples},
                              {200.0, 50 * kNanosPerMilli, defaults.window_samples},
                              {200.0, 20 * kNanosPerMilli, defaults.window_samples},
                              {-200.0, 50 * kNanosPerMilli, defaults.window_samples},
                              {0.0, 50 * kNanosPerMilli, defaults.window_samples},
                              {200.0, 50 * kNanosPerMilli, 512}};
  for (const Row& row : rows) {
    std::vector<std::vector<RunResult>> per_check(checks.size());
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto r =
          run(static_cast<std::uint64_t>(seed), row.drift, row.interval, row.window, checks);
      for (std::size_t i = 0; i < checks.size(); ++i) per_check[i].push_back(r[i]);
    }
    for (std::size_t i = 0; i < checks.size(); ++i) {
      std::vector<double> err, drift_err, unc;
      int covered = 0;
      for (const auto& r : per_check[i]) {
        err.push_back(r.error_ms);
        drift_err.push_back(r.drift_error_ppm);
        unc.push_back(r.uncertainty_ms);
        covered += r.covered ? 1 : 0;
      }
      const auto e = percentiles(err);
      const auto d = percentiles(drift_err);
      const auto u = percentiles(unc);
      char every[16];
      if (row.interval > 0) {
        std::snprintf(every, sizeof every, "%.0f", static_cast<double>(row.interval) / 1e6);
      } else {
        std::snprintf(every, sizeof every, "sched");
      }
      std::printf("%9.0f %8s %6zu %3.0f s %8.3f %8.3f %8.3f %8.3f %10.1f %10.1f %7.1f%% %8.3f\n",
                  row.drift, every, row.window, checks[i], e.p50, e.p95, e.p99, e.max, d.p95, d.max,
                  100.0 * covered / static_cast<double>(seeds), u.p50);
    }
  }
  std::printf("\n");
}

// Cost of one add_sample with a full window of state.range(0) samples (the default is 1200).
void BM_AddSample(benchmark::State& state) {
  ManualClock truth(1000 * kNanosPerSecond);
  SkewedClock master(truth, 0, 0.0);
  SkewedClock client(truth, -3'700'000'000, 200.0);
  ClockSyncConfig config;
  config.window_samples = static_cast<std::size_t>(state.range(0));
  config.window_ns = 3600 * kNanosPerSecond;
  ClockSyncEstimator estimator(client, config);
  SimulatedTimeSyncLink link(truth, master, client, SimulatedLinkConfig{}, 42);
  // Pre-generate samples so the benchmark measures the estimator, not the simulator.
  std::vector<TimeSyncSample> samples;
  Nanos t = 1000 * kNanosPerSecond;
  for (int i = 0; i < 4096; ++i, t += kRequestIntervalNs)
    samples.push_back(link.exchange(t).sample);
  for (std::size_t i = 0; i < config.window_samples; ++i) estimator.add_sample(samples[i % 4096]);
  std::size_t i = config.window_samples;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator.add_sample(samples[i % samples.size()]));
    if (++i % samples.size() == 0) {
      state.PauseTiming();
      estimator.reset();
      for (std::size_t j = 0; j < config.window_samples; ++j) estimator.add_sample(samples[j]);
      i = config.window_samples;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_AddSample)->Arg(64)->Arg(512)->Arg(1200);

void BM_ToMaster(benchmark::State& state) {
  ManualClock truth(1000 * kNanosPerSecond);
  SkewedClock client(truth, -3'700'000'000, 200.0);
  ClockSyncEstimator estimator(client);
  estimator.add_sample(make_sample(1000, 2000, 2010, 1100));
  Nanos local = 5000;
  for (auto _ : state) benchmark::DoNotOptimize(estimator.to_master(++local));
}
BENCHMARK(BM_ToMaster);

}  // namespace

int main(int argc, char** argv) {
  // --seeds=N (before the Google Benchmark flags) sets the number of simulated runs per row.
  int seeds = 200;
  if (argc > 1 && std::string_view(argv[1]).starts_with("--seeds=")) {
    seeds = std::max(1, std::atoi(argv[1] + 8));
    argv[1] = argv[0];
    ++argv;
    --argc;
  }
  print_accuracy_table(seeds);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

#pragma once
// A simulated time-sync link for tests and benchmarks: true time on a ManualClock, a master clock
// and a client clock read from it (e.g. SkewedClocks), and random one-way delays each way.

#include <cstdint>
#include <random>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/clock/clock_sync.hpp"

namespace sigtrack::clock {

struct SimulatedLinkConfig {
  // Each one-way delay is uniform in [min, max], drawn independently for each direction.
  Nanos min_one_way_delay_ns = 0;
  Nanos max_one_way_delay_ns = 20 * kNanosPerMilli;
  // Master time between receiving the request (t2) and sending the reply (t3).
  Nanos master_turnaround_ns = 50'000;
  // With this probability an exchange has one direction held up by spike_delay_ns more.
  double spike_probability = 0.0;
  Nanos spike_delay_ns = 200 * kNanosPerMilli;
  enum class SpikeDirection { kForward, kBackward, kEither };
  SpikeDirection spike_direction = SpikeDirection::kEither;
};

struct SimulatedExchange {
  TimeSyncSample sample;
  Nanos true_send_ns = 0;     // true time of t1
  Nanos true_arrival_ns = 0;  // true time of t4: when the client may use the sample
  Nanos forward_delay_ns = 0;
  Nanos backward_delay_ns = 0;
};

class SimulatedTimeSyncLink {
 public:
  // master and client must read their time from true_time.
  SimulatedTimeSyncLink(ManualClock& true_time, const Clock& master, const Clock& client,
                        SimulatedLinkConfig config, std::uint64_t seed)
      : true_time_(true_time), master_(master), client_(client), config_(config), rng_(seed) {}

  // One request sent at true time true_send_ns. Moves true_time to each of the four instants in
  // turn and leaves it at the arrival (exchanges may overlap: sort them by arrival before use).
  SimulatedExchange exchange(Nanos true_send_ns) {
    std::uniform_int_distribution<Nanos> delay(config_.min_one_way_delay_ns,
                                               config_.max_one_way_delay_ns);
    SimulatedExchange x;
    x.true_send_ns = true_send_ns;
    x.forward_delay_ns = delay(rng_);
    x.backward_delay_ns = delay(rng_);
    if (config_.spike_probability > 0.0 &&
        std::bernoulli_distribution(config_.spike_probability)(rng_)) {
      bool forward = config_.spike_direction == SimulatedLinkConfig::SpikeDirection::kForward;
      if (config_.spike_direction == SimulatedLinkConfig::SpikeDirection::kEither) {
        forward = std::bernoulli_distribution(0.5)(rng_);
      }
      (forward ? x.forward_delay_ns : x.backward_delay_ns) += config_.spike_delay_ns;
    }
    true_time_.set_ns(true_send_ns);
    x.sample.t1_local_ns = client_.now_ns();
    true_time_.set_ns(true_send_ns + x.forward_delay_ns);
    x.sample.t2_master_ns = master_.now_ns();
    true_time_.set_ns(true_send_ns + x.forward_delay_ns + config_.master_turnaround_ns);
    x.sample.t3_master_ns = master_.now_ns();
    x.true_arrival_ns =
        true_send_ns + x.forward_delay_ns + config_.master_turnaround_ns + x.backward_delay_ns;
    true_time_.set_ns(x.true_arrival_ns);
    x.sample.t4_local_ns = client_.now_ns();
    return x;
  }

 private:
  ManualClock& true_time_;
  const Clock& master_;
  const Clock& client_;
  SimulatedLinkConfig config_;
  std::mt19937_64 rng_;
};

}  // namespace sigtrack::clock

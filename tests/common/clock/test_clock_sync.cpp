#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "sigtrack/clock/clock_sync.hpp"
#include "sigtrack/clock/skewed_clock.hpp"
#include "sigtrack/clock/sync_simulation.hpp"

namespace sigtrack::clock {
namespace {

constexpr Nanos kMs = kNanosPerMilli;
constexpr Nanos kS = kNanosPerSecond;

// One request every 50 ms: the runtime's default once synced (ClockSyncScheduleConfig; it is
// faster, 20 ms, until then). Why not 100 ms: over this link the error after 10 s exchanges
// shrinks like 1/N, and at 100 ms bench_clock_sync measures a p99 of 1.2 ms, above the 1 ms the
// issue asks for; at 50 ms p99 is 0.5 ms and the worst of 300 seeds 0.7 ms.
constexpr Nanos kRequestIntervalNs = 50 * kMs;
constexpr int kSeeds = 20;

// A client syncing to a master over a simulated link, in true (simulated) time. The master's
// clock is true time unless a test steps it; the client's clock is offset and drifting.
class SyncRig {
 public:
  SyncRig(Nanos client_offset_ns, double client_drift_ppm, std::uint64_t seed,
          SimulatedLinkConfig link = {}, ClockSyncConfig config = {})
      : client_(truth_, client_offset_ns, client_drift_ppm),
        estimator_(client_, config),
        link_(truth_, master_, client_, link, seed),
        next_send_(kStart) {}

  // Runs to true time kStart + t_ns: requests every interval, replies delivered in arrival order
  // (a delayed reply may overtake nothing, but later requests' replies may overtake it).
  void run_until(Nanos t_ns, Nanos interval_ns = kRequestIntervalNs) {
    const Nanos until = kStart + t_ns;
    for (;;) {
      auto first = std::min_element(in_flight_.begin(), in_flight_.end(), [](auto& a, auto& b) {
        return a.true_arrival_ns < b.true_arrival_ns;
      });
      const Nanos next_arrival = first == in_flight_.end() ? until + 1 : first->true_arrival_ns;
      if (sending_ && next_send_ <= next_arrival && next_send_ <= until) {
        in_flight_.push_back(link_.exchange(next_send_));
        ++requests_sent_;
        next_send_ += interval_fn_ ? interval_fn_() : interval_ns;
      } else if (next_arrival <= until) {
        truth_.set_ns(first->true_arrival_ns);
        estimator_.add_sample(first->sample);
        in_flight_.erase(first);
      } else {
        break;
      }
    }
    truth_.set_ns(until);
  }

  // to_master(local now) minus the master's true reading now, in ms.
  double error_ms() const {
    return static_cast<double>(estimator_.to_master(client_.now_ns()) - master_.now_ns()) / 1e6;
  }
  double uncertainty_ms() const { return estimator_.uncertainty_ms(); }

  void stop_sending() { sending_ = false; }
  void set_interval_fn(std::function<Nanos()> fn) { interval_fn_ = std::move(fn); }
  int requests_sent() const { return requests_sent_; }

  static constexpr Nanos kStart = 1000 * kS;  // true time starts at an arbitrary non-zero value
  ManualClock truth_{kStart};
  SkewedClock master_{truth_, 0, 0.0};
  SkewedClock client_;
  ClockSyncEstimator estimator_;

 private:
  SimulatedTimeSyncLink link_;
  std::vector<SimulatedExchange> in_flight_;
  Nanos next_send_;
  bool sending_ = true;
  int requests_sent_ = 0;
  std::function<Nanos()> interval_fn_;
};

TEST(TimeSyncSample, OffsetAndDelayByHand) {
  // t1 = 100, t2 = 1150, t3 = 1160, t4 = 230: theta = ((1150-100) + (1160-230)) / 2 = 990,
  // delta = (230-100) - (1160-1150) = 120, midpoint (100+230)/2 = 165.
  const TimeSyncSample s = make_sample(100, 1150, 1160, 230);
  EXPECT_DOUBLE_EQ(s.offset_ns(), 990.0);
  EXPECT_EQ(s.delay_ns(), 120);
  EXPECT_EQ(s.midpoint_local_ns(), 165);
}

TEST(ClockSyncEstimator, NoSamplesIsNotSynced) {
  ManualClock local(5 * kS);
  ClockSyncEstimator est(local);
  EXPECT_FALSE(est.synced());
  EXPECT_FALSE(est.estimate().valid);
  EXPECT_EQ(est.to_master(123456789), 123456789);
  EXPECT_EQ(est.to_local(987654321), 987654321);
  EXPECT_TRUE(std::isinf(est.uncertainty_ms()));
  const MasterStamp st = est.stamp(42);
  EXPECT_EQ(st.master_ns, 42);
  EXPECT_EQ(st.local_ns, 42);
  EXPECT_FALSE(st.synced);
}

TEST(ClockSyncEstimator, RejectsImplausibleSamples) {
  ManualClock local;
  ClockSyncEstimator est(local);
  EXPECT_EQ(est.add_sample(make_sample(1000, 5000, 5010, 900)), SampleVerdict::kRejectedImplausible)
      << "t4 < t1";
  EXPECT_EQ(est.add_sample(make_sample(1000, 5000, 4990, 1100)),
            SampleVerdict::kRejectedImplausible)
      << "t3 < t2";
  // Master turnaround 500 ns inside a 100 ns round trip: a negative delay.
  EXPECT_EQ(est.add_sample(make_sample(1000, 5000, 5500, 1100)),
            SampleVerdict::kRejectedImplausible)
      << "negative delay";
  EXPECT_EQ(est.add_sample(make_sample(0, 5000, 5010, 2 * kS)), SampleVerdict::kRejectedImplausible)
      << "round trip over max_round_trip_ns (1 s)";
  EXPECT_FALSE(est.estimate().valid);
  EXPECT_EQ(est.stats().rejected_implausible, 4u);
  EXPECT_EQ(est.stats().samples_accepted, 0u);
}

TEST(ClockSyncEstimator, OneSampleByHand) {
  // Master = local + 5 ms. Sent at local 0, 4 ms out, 1 ms at the master, 2 ms back:
  // t1 = 0, t2 = 0 + 5 + 4 = 9 ms, t3 = 10 ms, t4 = 10 - 5 + 2 = 7 ms. theta = ((9-0)+(10-7))/2 =
  // 6 ms (1 ms off because the path is asymmetric), delta = 7 - 1 = 6 ms, midpoint 3.5 ms.
  ManualClock local(7 * kMs);
  ClockSyncEstimator est(local);
  ASSERT_EQ(est.add_sample(make_sample(0, 9 * kMs, 10 * kMs, 7 * kMs)), SampleVerdict::kAccepted);
  const ClockEstimate e = est.estimate();
  ASSERT_TRUE(e.valid);
  EXPECT_FALSE(e.drift_estimated);
  EXPECT_EQ(est.to_master(3'500'000), 9'500'000);  // 3.5 ms + theta
  EXPECT_EQ(est.to_local(9'500'000), 3'500'000);
  // All a lone sample proves is the offset within theta +- delta/2 = [3, 9] ms: the uncertainty
  // is delta/2 = 3 ms, plus what an unknown drift (up to drift_limit_ppm = 500) could add over
  // the 3.5 ms from t1 (or t4) to the midpoint (500e-6 * 3.5 ms = 1.75 us) and the 1 us floor.
  EXPECT_NEAR(est.uncertainty_ms_at(3'500'000), 3.00275, 1e-6);
  EXPECT_GE(est.uncertainty_ms_at(3'500'000), 1.0) << "must cover the true error, 1 ms";
  EXPECT_EQ(est.estimate().min_delay_ns, 6 * kMs);
}

// The test: a peer clock offset by several seconds, drifting, 0-20 ms symmetric random
// delays; the estimated offset within 1 ms of the truth after 10 s. Every seed must pass: over
// 300 seeds bench_clock_sync finds a worst case of 0.71 ms, so 1 ms is met with margin and a
// failure here means the estimator got worse, not bad luck.
class ConvergesAfterTenSeconds : public ::testing::TestWithParam<double> {};

TEST_P(ConvergesAfterTenSeconds, WithinOneMillisecondForEverySeed) {
  const double drift_ppm = GetParam();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SyncRig rig(-3'700'000'000, drift_ppm, static_cast<std::uint64_t>(seed));
    rig.run_until(10 * kS);
    EXPECT_LT(std::abs(rig.error_ms()), 1.0) << "seed " << seed << " drift " << drift_ppm;
    EXPECT_TRUE(rig.estimator_.synced()) << "seed " << seed;
    EXPECT_EQ(rig.estimator_.stats().master_steps, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Drifts, ConvergesAfterTenSeconds, ::testing::Values(200.0, -200.0, 0.0));

// Over a slow link (30-40 ms each way, a LAN with a loaded hop or a VPN) the uncertainty cannot
// go below half the smallest round trip, ~30 ms: the estimate is as good as the link allows and
// says so (synced), and its uncertainty still covers the true error. A link whose round trips
// vary from 60 to 80 ms but whose estimate has not settled yet (one sample) is not synced.
TEST(ClockSyncEstimator, SyncedOverASlowLinkOnceAsGoodAsTheLinkAllows) {
  SimulatedLinkConfig slow;
  slow.min_one_way_delay_ns = 30 * kMs;
  slow.max_one_way_delay_ns = 40 * kMs;
  for (int seed = 1; seed <= 5; ++seed) {
    SyncRig rig(-3'700'000'000, 200.0, static_cast<std::uint64_t>(seed), slow);
    rig.run_until(100 * kMs);  // one reply in
    EXPECT_FALSE(rig.estimator_.synced()) << "seed " << seed;
    rig.run_until(10 * kS);
    EXPECT_TRUE(rig.estimator_.synced()) << "seed " << seed;
    EXPECT_GE(rig.uncertainty_ms(), 30.0) << "seed " << seed;  // the link's floor
    EXPECT_LE(std::abs(rig.error_ms()), rig.uncertainty_ms()) << "seed " << seed;
  }
}

TEST(ClockSyncEstimator, DriftWithinTwentyPpmAfterAMinute) {
  // After 10 s the drift is still loose (bench: p95 58 ppm, it is pinned by the few smallest
  // delays at both ends of a short window); after 60 s the bench's worst case is 4.7 ppm, so
  // the 20 ppm is checked there with margin.
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SyncRig rig(-3'700'000'000, 200.0, static_cast<std::uint64_t>(seed));
    rig.run_until(60 * kS);
    const ClockEstimate e = rig.estimator_.estimate();
    ASSERT_TRUE(e.drift_estimated);
    EXPECT_NEAR(e.drift_ppm, 200.0, 20.0) << "seed " << seed;
    EXPECT_LT(std::abs(rig.error_ms()), 0.5) << "seed " << seed;  // bench: worst 0.13 ms
  }
}

TEST(ClockSyncEstimator, UncertaintyCoversTheTrueErrorAndIsUseful) {
  // The uncertainty is a hard bound (non-negative delays, a clock that is linear over the
  // window), which the simulation satisfies exactly: every check must be covered.
  int checks = 0, covered = 0;
  std::vector<double> at_ten_seconds;
  for (int seed = 1; seed <= 10; ++seed) {
    SyncRig rig(-3'700'000'000, 200.0, static_cast<std::uint64_t>(seed));
    for (Nanos t = 200 * kMs; t <= 30 * kS; t += 100 * kMs) {
      rig.run_until(t);
      ++checks;
      if (std::abs(rig.error_ms()) <= rig.uncertainty_ms()) ++covered;
      if (t == 10 * kS) at_ten_seconds.push_back(rig.uncertainty_ms());
    }
  }
  EXPECT_EQ(covered, checks);
  // And it is not vacuous: the median after 10 s is below the 1 ms the error has to meet
  // (bench: 0.34 ms).
  std::sort(at_ten_seconds.begin(), at_ten_seconds.end());
  EXPECT_LT(at_ten_seconds[at_ten_seconds.size() / 2], 1.0);
}

TEST(ClockSyncEstimator, UncertaintyGrowsWithAge) {
  SyncRig rig(-3'700'000'000, 200.0, 3);
  rig.run_until(10 * kS);
  rig.stop_sending();
  rig.run_until(10 * kS + 100 * kMs);  // deliver what is in flight
  const double fresh = rig.uncertainty_ms();
  std::vector<double> seen{fresh};
  for (Nanos age : {1 * kS, 10 * kS, 60 * kS, 600 * kS}) {
    rig.run_until(10 * kS + age);
    seen.push_back(rig.uncertainty_ms());
    EXPECT_LE(std::abs(rig.error_ms()), rig.uncertainty_ms()) << "age " << age;
  }
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]) << i;
  // Ten minutes without a sample: no longer good enough to call synced.
  EXPECT_FALSE(rig.estimator_.synced());
}

TEST(ClockSyncEstimator, AsymmetricDelaySpikesDoNotBreakIt) {
  // One exchange in five has one direction held up 200 ms more (a retransmission, a stalled
  // queue): its offset is 100 ms off but its interval still holds the truth, and it never
  // touches the hull of smallest delays. Some replies also arrive after later ones.
  for (auto direction : {SimulatedLinkConfig::SpikeDirection::kBackward,
                         SimulatedLinkConfig::SpikeDirection::kForward}) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      SimulatedLinkConfig link;
      link.spike_probability = 0.2;
      link.spike_delay_ns = 200 * kMs;
      link.spike_direction = direction;
      SyncRig rig(-3'700'000'000, 200.0, static_cast<std::uint64_t>(seed), link);
      rig.run_until(10 * kS);
      EXPECT_LT(std::abs(rig.error_ms()), 1.0) << "seed " << seed;
      EXPECT_EQ(rig.estimator_.stats().master_steps, 0u);
      EXPECT_EQ(rig.estimator_.stats().rejected_outliers, 0u);
    }
  }
}

TEST(ClockSyncEstimator, MasterStepResetsTheWindow) {
  for (Nanos step : {Nanos{2 * kS}, Nanos{-50 * kMs}}) {
    SyncRig rig(-3'700'000'000, 200.0, 5);
    rig.run_until(10 * kS);
    ASSERT_LT(std::abs(rig.error_ms()), 1.0);
    const std::size_t before = rig.estimator_.estimate().samples_in_window;
    rig.master_.set_offset_ns(step);  // the master was reset
    rig.run_until(10 * kS + 60 * kMs);
    // One sample after the step is held back: the old estimate stands, now off by the step.
    EXPECT_EQ(rig.estimator_.stats().master_steps, 0u);
    EXPECT_NEAR(rig.error_ms(), -static_cast<double>(step) / 1e6, 1.0);
    // Three samples that agree confirm it (step_confirm_samples): the window restarts from
    // them, too few to call synced until the fresh window has grown.
    Nanos t = 10 * kS + 60 * kMs;
    while (rig.estimator_.stats().master_steps == 0 && t < 11 * kS) rig.run_until(t += 10 * kMs);
    EXPECT_EQ(rig.estimator_.estimate().samples_in_window, 3u);
    EXPECT_FALSE(rig.estimator_.synced());
    rig.run_until(10 * kS + 500 * kMs);
    const ClockSyncStats stats = rig.estimator_.stats();
    EXPECT_EQ(stats.master_steps, 1u) << "step " << step;
    // The step as measured: within the delays (+-20 ms) of the true one.
    EXPECT_NEAR(stats.last_step_ms, static_cast<double>(step) / 1e6, 20.0);
    EXPECT_LT(rig.estimator_.estimate().samples_in_window, before);
    rig.run_until(20 * kS + 500 * kMs);
    EXPECT_LT(std::abs(rig.error_ms()), 1.0) << "10 s after a step of " << step;
    EXPECT_EQ(rig.estimator_.stats().master_steps, 1u);
  }
}

TEST(ClockSyncEstimator, LoneOutlierIsHeldBackAndDropped) {
  SyncRig rig(-3'700'000'000, 200.0, 6);
  rig.run_until(10 * kS);
  const double before_ms = rig.error_ms();
  // A reply whose master stamps are 1 s off (a bug on the master, a corrupted reply).
  const Nanos t1 = rig.client_.now_ns();
  const Nanos m = rig.master_.now_ns() + kS;
  EXPECT_EQ(rig.estimator_.add_sample(make_sample(t1, m, m + 10'000, t1 + 20'000)),
            SampleVerdict::kHeldBack);
  EXPECT_DOUBLE_EQ(rig.error_ms(), before_ms) << "the held-back sample must not move the estimate";
  rig.run_until(11 * kS);
  const ClockSyncStats stats = rig.estimator_.stats();
  EXPECT_EQ(stats.rejected_outliers, 1u);
  EXPECT_EQ(stats.master_steps, 0u);
  EXPECT_LT(std::abs(rig.error_ms()), 1.0);
}

// A clock whose rate changes at a given base time (an NTP daemon slewing the local clock).
class RateChangeClock final : public Clock {
 public:
  RateChangeClock(const Clock& base, Nanos offset_ns, double ppm_before, Nanos change_at_ns,
                  double ppm_after)
      : base_(base),
        offset_(offset_ns),
        before_(ppm_before),
        at_(change_at_ns),
        after_(ppm_after) {}
  Nanos now_ns() const override {
    const Nanos b = base_.now_ns();
    const double ppm = b < at_ ? before_ : after_;
    const double reading_at_change = static_cast<double>(at_) * before_ * 1e-6;
    const double extra = b < at_ ? static_cast<double>(b) * before_ * 1e-6
                                 : reading_at_change + static_cast<double>(b - at_) * ppm * 1e-6;
    return offset_ + b + std::llround(extra);
  }
  void sleep_until_ns(Nanos) override {}

 private:
  const Clock& base_;
  Nanos offset_;
  double before_;
  Nanos at_;
  double after_;
};

TEST(ClockSyncEstimator, RecoversFromARateChange) {
  // The local clock's rate jumps by 100 ppm after 30 s (a daemon slewing CLOCK_MONOTONIC). Until
  // the samples contradict the old line the estimate lags (the bound assumes one rate over the
  // window and is not promised meanwhile); once they do, old samples are dropped. Checked: the
  // inconsistency is seen, the error stays under 1.5 ms throughout (worst of 50 seeds in a
  // sweep: 0.98 ms), and once the window holds only the new rate (60 s later) the error is
  // covered again and the drift is the new one.
  for (int seed = 1; seed <= 5; ++seed) {
    ManualClock truth(SyncRig::kStart);
    SkewedClock master(truth, 0, 0.0);
    RateChangeClock client(truth, -3'700'000'000, 200.0, SyncRig::kStart + 30 * kS, 300.0);
    ClockSyncEstimator est(client);
    SimulatedTimeSyncLink link(truth, master, client, SimulatedLinkConfig{},
                               static_cast<std::uint64_t>(seed));
    double worst_ms = 0.0;
    for (Nanos t = 0; t <= 100 * kS; t += kRequestIntervalNs) {
      // In order: the 50 ms interval exceeds the 40 ms worst round trip.
      est.add_sample(link.exchange(SyncRig::kStart + t).sample);
      const double error_ms =
          std::abs(static_cast<double>(est.to_master(client.now_ns()) - master.now_ns()) / 1e6);
      if (t >= 10 * kS) worst_ms = std::max(worst_ms, error_ms);
      if (t >= 95 * kS) {
        EXPECT_LE(error_ms, est.uncertainty_ms()) << "seed " << seed << " t " << t;
      }
    }
    EXPECT_GT(est.stats().inconsistent_drops, 0u) << "seed " << seed;
    EXPECT_LT(worst_ms, 1.5) << "seed " << seed;
    EXPECT_NEAR(est.estimate().drift_ppm, 300.0, 20.0) << "seed " << seed;
  }
}

TEST(ClockSyncEstimator, MappingsInvertEachOther) {
  SyncRig rig(-3'700'000'000, -200.0, 11);
  rig.run_until(10 * kS);
  const ClockEstimate e = rig.estimator_.estimate();
  ASSERT_TRUE(e.valid);
  for (Nanos local :
       {e.reference_local_ns, e.reference_local_ns - 7 * kS, e.reference_local_ns + 100 * kS}) {
    const Nanos master = rig.estimator_.to_master(local);
    EXPECT_NEAR(static_cast<double>(rig.estimator_.to_local(master)), static_cast<double>(local),
                1.0);
    EXPECT_EQ(e.to_master(local), master) << "the snapshot maps like the estimator";
  }
  const MasterStamp st = rig.estimator_.stamp(e.reference_local_ns);
  EXPECT_EQ(st.master_ns, rig.estimator_.to_master(e.reference_local_ns));
  EXPECT_EQ(st.local_ns, e.reference_local_ns);
  EXPECT_DOUBLE_EQ(st.uncertainty_ms, rig.estimator_.uncertainty_ms_at(e.reference_local_ns));
  EXPECT_TRUE(st.synced);
}

TEST(ClockSyncEstimator, WindowLimits) {
  ClockSyncConfig by_count;
  by_count.window_samples = 16;
  SyncRig a(0, 100.0, 1, {}, by_count);
  a.run_until(5 * kS);
  EXPECT_EQ(a.estimator_.estimate().samples_in_window, 16u);

  ClockSyncConfig by_age;
  by_age.window_ns = 1 * kS;
  SyncRig b(0, 100.0, 1, {}, by_age);
  b.run_until(5 * kS);
  // 1 s of samples 50 ms apart: 20 or 21 of them.
  EXPECT_GE(b.estimator_.estimate().samples_in_window, 20u);
  EXPECT_LE(b.estimator_.estimate().samples_in_window, 21u);
  EXPECT_LT(std::abs(b.error_ms()), b.uncertainty_ms());
}

TEST(ClockSyncSchedule, FastUntilSyncedThenSteady) {
  const ClockSyncSchedule schedule;
  EXPECT_EQ(schedule.interval_ns(false), 20 * kMs);
  EXPECT_EQ(schedule.interval_ns(true), 50 * kMs);
  EXPECT_EQ(schedule.next_request_ns(1000, true), 1000 + 50 * kMs);
  // The runtime's default is never slower than what the sync tests assume.
  EXPECT_LE(schedule.interval_ns(true), kRequestIntervalNs);

  // Driven by the schedule, a client is synced within 2 s and then requests at the steady rate.
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SyncRig rig(-3'700'000'000, 200.0, static_cast<std::uint64_t>(seed));
    rig.set_interval_fn([&] { return schedule.interval_ns(rig.estimator_.synced()); });
    std::optional<Nanos> synced_at;
    for (Nanos t = 100 * kMs; t <= 2 * kS && !synced_at; t += 100 * kMs) {
      rig.run_until(t);
      if (rig.estimator_.synced()) synced_at = t;
    }
    ASSERT_TRUE(synced_at.has_value()) << "seed " << seed;
    const int sent = rig.requests_sent();
    rig.run_until(*synced_at + 10 * kS);
    EXPECT_NEAR(rig.requests_sent() - sent, 200, 2) << "10 s at 50 ms, seed " << seed;
  }
}

TEST(SimulatedTimeSyncLink, FixedDelaysGiveTheTrueOffset) {
  ManualClock truth(100 * kS);
  SkewedClock master(truth, 0, 0.0);
  SkewedClock client(truth, kS, 0.0);  // local = true + 1 s, so master - local = -1 s
  SimulatedLinkConfig config;
  config.min_one_way_delay_ns = config.max_one_way_delay_ns = 5 * kMs;
  config.master_turnaround_ns = 1 * kMs;
  SimulatedTimeSyncLink link(truth, master, client, config, 1);
  const SimulatedExchange x = link.exchange(200 * kS);
  EXPECT_EQ(x.sample.t1_local_ns, 201 * kS);
  EXPECT_EQ(x.sample.t2_master_ns, 200 * kS + 5 * kMs);
  EXPECT_EQ(x.sample.t3_master_ns, 200 * kS + 6 * kMs);
  EXPECT_EQ(x.sample.t4_local_ns, 201 * kS + 11 * kMs);
  EXPECT_EQ(x.true_arrival_ns, 200 * kS + 11 * kMs);
  EXPECT_DOUBLE_EQ(x.sample.offset_ns(), -1e9);
  EXPECT_EQ(x.sample.delay_ns(), 10 * kMs);
}

}  // namespace
}  // namespace sigtrack::clock

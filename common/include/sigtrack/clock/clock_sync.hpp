#pragma once
// Clock synchronisation with the time master (DESIGN.md, "Time"): an NTP-style four-timestamp
// exchange, minimum-delay filtering, and a fit of offset and drift with an honest uncertainty.
// Pure library: no sockets. The transport sends TimeSyncRequest/TimeSyncReply and feeds the four
// timestamps in; nodes stamp events with to_master() / stamp().
//
// Why this approach. Each exchange gives the offset theta = ((t2-t1)+(t3-t4))/2 and the round-trip
// delay delta = (t4-t1)-(t3-t2). Since neither one-way delay can be negative, the true offset lies
// in [theta - delta/2, theta + delta/2] whatever the asymmetry: the sample with the smallest delay
// is the one to trust. That is the core of Mills' NTP clock filter (RFC 5905 sec. 10; D. L. Mills,
// "Internet time synchronization: the Network Time Protocol", IEEE Trans. Commun. 1991), which
// keeps the minimum-delay sample of the last eight.
//
// With drift the offset is a line, offset(local) = a + b * (local - ref), and the same fact holds
// per direction: the request says a + b*(t1-ref) <= t2 - t1 (it cannot arrive before it left) and
// the reply says a + b*(t4-ref) >= t3 - t4. Every line that is true to the data passes below the
// "upper" points (t1, t2-t1) and above the "lower" points (t4, t3-t4); only the lower convex hull
// of the first set and the upper hull of the second matter, i.e. the exchanges with the smallest
// one-way delays in each direction (minimum-delay filtering, per direction, along the whole
// window). The lines that fit form a small polygon in (a, b). This is the linear-programming view
// of clock skew estimation (Moon, Skelly & Towsley, "Estimation and removal of clock skew from
// network delay measurements", INFOCOM 1999), kept to two parameters so it is solved exactly with
// two convex hulls. The estimate is the polygon's centroid (see solve() for why); the uncertainty
// is how far any line in it can be from the estimate at the asked time, which needs no symmetry
// assumption at all. Timestamping latency (t1 read before the send, t2 after the receive...) only
// loosens the constraints, so the bound holds for user-space stamps too. Delay spikes (one
// direction held up by 200 ms) add loose constraints that never touch the hulls. Because an error
// is bounded by the smallest delays instead of averaged over all of them, it shrinks like 1/N, not
// 1/sqrt(N) (bench_clock_sync: 6x the samples, 6x smaller median error). A weighted least-squares
// line (weights 1/delta^2, the lowest-delay half of the window) was tried first: at one request
// per 100 ms its p95 error after 10 s was 1.4 ms (this: 0.77 ms) and its drift error ~200 ppm.
// Drift is fitted only once the window spans min_drift_span_ns; before that the slope is held at 0
// and the uncertainty still covers every slope up to drift_limit_ppm.
//
// Honest uncertainty: the feasible spread at the asked time (grows with the distance from the data
// and with a short window), plus the constraint violation when no line fits all samples (the fit
// residual), plus holdover_drift_ppm of the age of the newest sample. It is a hard bound as long as
// both clocks keep one rate over the window. When a rate changes (a daemon slewing
// CLOCK_MONOTONIC), the estimate lags until samples contradict the line; then the window is cut
// back past the change (see refit_locked()). In the tests a 100 ppm rate step costs up to ~1 ms
// of error before that happens. A sample whose offset interval misses every feasible line by more
// than step_threshold_ns is held back; step_confirm_samples such samples in a row that agree with
// each other mean the master's clock stepped: the window restarts from them and
// stats().master_steps counts it (for the runtime to log; nothing is logged here).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::clock {

// One four-timestamp exchange. t1 client send and t4 client receive are on the client's (local)
// clock; t2 master receive and t3 master send are on the master's clock. All in ns.
struct TimeSyncSample {
  Nanos t1_local_ns = 0;
  Nanos t2_master_ns = 0;
  Nanos t3_master_ns = 0;
  Nanos t4_local_ns = 0;

  // theta = ((t2 - t1) + (t3 - t4)) / 2: master minus local, at the exchange's midpoint.
  double offset_ns() const;
  // delta = (t4 - t1) - (t3 - t2): the round trip minus the master's turnaround.
  Nanos delay_ns() const { return (t4_local_ns - t1_local_ns) - (t3_master_ns - t2_master_ns); }
  // The local instant theta refers to: the midpoint of t1 and t4.
  Nanos midpoint_local_ns() const { return t1_local_ns + (t4_local_ns - t1_local_ns) / 2; }
};

// The master's side: t2 is read when a request arrives, t3 just before the reply goes out.
inline TimeSyncSample make_sample(Nanos t1_local_ns, Nanos t2_master_ns, Nanos t3_master_ns,
                                  Nanos t4_local_ns) {
  return TimeSyncSample{t1_local_ns, t2_master_ns, t3_master_ns, t4_local_ns};
}

struct ClockSyncConfig {
  // The window: the most recent samples, at most this many and at most this old (measured from the
  // newest sample). 1200 samples is 60 s at the default 50 ms request interval: long enough to pin
  // the drift to a few ppm, short enough that a crystal's temperature drift stays near linear.
  std::size_t window_samples = 1200;
  Nanos window_ns = 60 * kNanosPerSecond;
  // Drift is fitted only once the window spans this much local time.
  Nanos min_drift_span_ns = 2 * kNanosPerSecond;
  // No two clocks differ in rate by more than this (crystals are +-100 ppm; a margin on top): it
  // bounds the slopes the uncertainty has to cover before the data pins them.
  double drift_limit_ppm = 500.0;
  // Unmodelled change of rate (temperature): the uncertainty grows by this many ppm of the time
  // since the newest sample.
  double holdover_drift_ppm = 1.0;
  // Added to every uncertainty: rounding to whole nanoseconds and the clock's read granularity.
  Nanos uncertainty_floor_ns = 1'000;
  // The linear model may be violated by this much (rounding) before the oldest samples are dropped
  // as being from a time the rate was different. Stamping latency never violates it (see above),
  // and a crystal's wander over a minute bends the line by well under a microsecond.
  Nanos consistency_tolerance_ns = 2'000;
  // Round trips longer than this are implausible (a stale reply, a stalled peer): rejected.
  Nanos max_round_trip_ns = kNanosPerSecond;
  // A master step: the offset intervals of step_confirm_samples consecutive samples miss every
  // feasible line by more than step_threshold_ns.
  Nanos step_threshold_ns = 10 * kNanosPerMilli;
  std::size_t step_confirm_samples = 3;
  // synced() turns true with at least this many samples in the window and the uncertainty now at
  // most synced_uncertainty_ms above half the window's smallest round trip (the link's floor: no
  // estimate can be better without knowing the one-way delays), and false again only above
  // lost_sync_uncertainty_ms over that floor (hysteresis: an uncertainty hovering at the
  // threshold must not flap the request rate), after a reset or a master step.
  std::size_t min_samples_for_sync = 8;
  double synced_uncertainty_ms = 2.0;
  double lost_sync_uncertainty_ms = 5.0;
};

// A snapshot of the estimate, usable without the estimator (and without its lock).
struct ClockEstimate {
  // One corner of the set of lines that fit the data: offset at reference_local_ns, and rate.
  struct Vertex {
    double offset_ns;
    double rate;
  };

  bool valid = false;            // false: no samples; the mappings below are then the identity
  bool drift_estimated = false;  // false: the window is too short, the slope is held at 0
  Nanos reference_local_ns = 0;  // the local time the line is anchored at (the newest sample)
  double offset_ns = 0.0;        // master minus local at reference_local_ns
  double offset_rate = 0.0;      // d(offset)/d(local), dimensionless
  double drift_ppm = 0.0;        // rate of the local clock against the master; > 0: local is fast
  double uncertainty_ms = 0.0;   // at newest_sample_local_ns
  Nanos newest_sample_local_ns = 0;
  std::size_t samples_in_window = 0;
  std::size_t samples_on_hull = 0;  // the exchanges that carry the estimate
  Nanos min_delay_ns = 0;           // smallest round trip in the window
  // The best smallest one-way slack any line achieves (>= 0: some line fits every sample; < 0: no
  // line does, the best one misses by this much).
  double margin_ns = 0.0;
  std::vector<Vertex> feasible;  // corners of the (relaxed) set of lines that fit the data
  double holdover_drift_ppm = 0.0;
  Nanos uncertainty_floor_ns = 0;

  double offset_ns_at(Nanos local_ns) const;
  Nanos to_master(Nanos local_ns) const;
  Nanos to_local(Nanos master_ns) const;
  // Bound on |to_master(local_ns) - true master time| while the rates hold (infinity when not
  // valid).
  double uncertainty_ms_at(Nanos local_ns) const;
  // The range of offsets at local_ns over all lines that fit the data.
  double min_offset_ns_at(Nanos local_ns) const;
  double max_offset_ns_at(Nanos local_ns) const;
};

// A local capture time put in the master's time base: the fields of wire's Header.
struct MasterStamp {
  Nanos master_ns = 0;
  Nanos local_ns = 0;
  double uncertainty_ms = 0.0;
  bool synced = false;
};

struct ClockSyncStats {
  std::uint64_t samples_added = 0;         // calls to add_sample
  std::uint64_t samples_accepted = 0;      // went into the window
  std::uint64_t rejected_implausible = 0;  // t4 < t1, t3 < t2, negative or huge round trip
  std::uint64_t rejected_outliers = 0;     // held back as a possible step, then not confirmed
  std::uint64_t inconsistent_drops = 0;    // old samples dropped because no line fitted them all
  std::uint64_t master_steps = 0;          // window resets after a confirmed step
  Nanos last_step_local_ns = 0;
  double last_step_ms = 0.0;  // size of the last step (new minus old offset)
};

// What add_sample did with a sample.
enum class SampleVerdict { kAccepted, kRejectedImplausible, kHeldBack, kMasterStep };

// Thread-safe: the transport thread adds samples while sensor threads stamp events.
class ClockSyncEstimator {
 public:
  // local_clock is the clock t1/t4 are read from; it answers "now" for uncertainty and synced.
  explicit ClockSyncEstimator(const Clock& local_clock, ClockSyncConfig config = {});

  SampleVerdict add_sample(const TimeSyncSample& sample);
  // Forget everything (e.g. the time master changed).
  void reset();

  ClockEstimate estimate() const;
  Nanos to_master(Nanos local_ns) const;  // local -> master time base (identity when not valid)
  Nanos to_local(Nanos master_ns) const;
  double uncertainty_ms() const;  // at local_clock.now_ns()
  double uncertainty_ms_at(Nanos local_ns) const;
  bool synced() const;  // see ClockSyncConfig::min_samples_for_sync
  MasterStamp stamp(Nanos local_ns) const;
  ClockSyncStats stats() const;
  const ClockSyncConfig& config() const { return config_; }

 private:
  struct Entry {
    TimeSyncSample sample;
    Nanos mid_ns;
  };

  void refit_locked();
  bool synced_locked(Nanos now_ns) const;

  const Clock& local_clock_;
  ClockSyncConfig config_;
  mutable std::mutex mutex_;
  std::deque<Entry> window_;
  std::vector<Entry> held_back_;  // candidates for a master step
  ClockEstimate estimate_;
  ClockSyncStats stats_;
  mutable bool synced_ = false;  // the hysteresis state of synced()
};

// When to send the next request: fast until synced, then the steady interval.
//
// Why 50 ms. The estimate's error is bounded by the smallest one-way delays the window has seen,
// and with N exchanges those shrink like 1/N. Over the link (one-way delays uniform in
// 0-20 ms, a clock 200 ppm off) bench_clock_sync measures, 10 s after the start: one request per
// 100 ms -> p99 1.2 ms (above the 1 ms the issue asks for); per 50 ms -> p99 0.5 ms, max 0.7 ms;
// per 20 ms -> max 0.5 ms. A request and its reply are ~100 bytes each, so 20 exchanges a second
// per node are nothing on the network or the master. The sync tests run at 50 ms throughout, so
// these defaults are never slower than what they check.
struct ClockSyncScheduleConfig {
  Nanos unsynced_interval_ns = 20 * kNanosPerMilli;
  Nanos synced_interval_ns = 50 * kNanosPerMilli;
};

class ClockSyncSchedule {
 public:
  explicit ClockSyncSchedule(ClockSyncScheduleConfig config = {}) : config_(config) {}
  Nanos interval_ns(bool synced) const {
    return synced ? config_.synced_interval_ns : config_.unsynced_interval_ns;
  }
  // The local time the next request is due, given when the last one was sent.
  Nanos next_request_ns(Nanos last_request_local_ns, bool synced) const {
    return last_request_local_ns + interval_ns(synced);
  }
  const ClockSyncScheduleConfig& config() const { return config_; }

 private:
  ClockSyncScheduleConfig config_;
};

}  // namespace sigtrack::clock

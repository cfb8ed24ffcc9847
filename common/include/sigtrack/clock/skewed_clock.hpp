#pragma once
// A clock that is wrong on purpose: offset and drift relative to a base clock. Tests give a node a
// skewed, drifting clock with it; the demo can start a node with one to show clock sync at work.

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::clock {

// now_ns() = offset_ns + (1 + drift_ppm * 1e-6) * base.now_ns(). A positive drift_ppm makes this
// clock run fast (it gains drift_ppm microseconds per second of base time).
class SkewedClock final : public Clock {
 public:
  // Throws std::invalid_argument when the rate 1 + drift_ppm * 1e-6 is not positive.
  SkewedClock(Clock& base, Nanos offset_ns, double drift_ppm);

  Nanos now_ns() const override { return to_skewed_ns(base_.now_ns()); }
  // Sleeps on the base clock until now_ns() >= t.
  void sleep_until_ns(Nanos t) override;

  // The skewed reading at a base time, and the earliest base time whose reading is >= skewed_ns.
  Nanos to_skewed_ns(Nanos base_ns) const;
  Nanos to_base_ns(Nanos skewed_ns) const;

  Nanos offset_ns() const { return offset_ns_; }
  double drift_ppm() const { return drift_ppm_; }
  // Steps the clock (e.g. to simulate a master that is reset): the reading jumps by the change.
  void set_offset_ns(Nanos offset_ns) { offset_ns_ = offset_ns; }

 private:
  Clock& base_;
  Nanos offset_ns_;
  double drift_ppm_;
};

}  // namespace sigtrack::clock

#pragma once
// Injected clocks. Every component that reads time takes a Clock&, so tests can give a node a
// skewed, drifting or manually stepped clock (DESIGN.md, "Time").

#include <cstdint>

namespace sigtrack::clock {

using Nanos = std::int64_t;

inline constexpr Nanos kNanosPerMilli = 1'000'000;
inline constexpr Nanos kNanosPerSecond = 1'000'000'000;

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time in nanoseconds (origin is the clock's own).
  virtual Nanos now_ns() const = 0;
  // Blocks until now_ns() >= t (a simulated clock jumps there instead).
  virtual void sleep_until_ns(Nanos t) = 0;
};

// CLOCK_MONOTONIC: shared by all processes of one host, never steps.
class SteadyClock final : public Clock {
 public:
  Nanos now_ns() const override;
  void sleep_until_ns(Nanos t) override;
  static SteadyClock& instance();
};

// A clock that only moves when told to; sleep_until_ns() jumps forward. For tests and fast replay.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Nanos start_ns = 0) : now_(start_ns) {}
  Nanos now_ns() const override { return now_; }
  void sleep_until_ns(Nanos t) override {
    if (t > now_) now_ = t;
  }
  void advance_ns(Nanos d) { now_ += d; }
  void set_ns(Nanos t) { now_ = t; }

 private:
  Nanos now_;
};

}  // namespace sigtrack::clock

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "sigtrack/clock/skewed_clock.hpp"

namespace sigtrack::clock {
namespace {

TEST(SkewedClock, HandValues) {
  ManualClock base(1'000'000'000);  // 1 s
  SkewedClock fast(base, 500, 200.0);
  // 500 ns + 1 s * (1 + 200e-6) = 1 s + 200 us + 500 ns.
  EXPECT_EQ(fast.now_ns(), 1'000'200'500);
  base.set_ns(2'500'000'000);
  // 500 ns + 2.5 s + 2.5 s * 200e-6 (= 500 us).
  EXPECT_EQ(fast.now_ns(), 2'500'500'500);

  base.set_ns(4'000'000'000);
  SkewedClock slow(base, -3'700'000'000, -50.0);
  // -3.7 s + 4 s - 4 s * 50e-6 (= 200 us) = 299.8 ms.
  EXPECT_EQ(slow.now_ns(), 299'800'000);
}

TEST(SkewedClock, ToBaseIsTheEarliestBaseTimeReachingTheReading) {
  ManualClock base;
  SkewedClock fast(base, 500, 200.0);
  EXPECT_EQ(fast.to_base_ns(1'000'200'500), 1'000'000'000);
  std::mt19937_64 rng(7);
  for (double drift : {200.0, -200.0, 0.0, 1e5, -9e5}) {
    SkewedClock c(base, -3'700'000'000, drift);
    std::uniform_int_distribution<Nanos> any(0, Nanos{1} << 50);
    for (int i = 0; i < 1000; ++i) {
      const Nanos t = any(rng);
      const Nanos b = c.to_base_ns(t);
      ASSERT_GE(c.to_skewed_ns(b), t) << "drift " << drift << " t " << t;
      ASSERT_LT(c.to_skewed_ns(b - 1), t) << "drift " << drift << " t " << t;
    }
  }
}

TEST(SkewedClock, SleepUntilWaitsOnTheBaseClock) {
  ManualClock base(1'000'000'000);
  SkewedClock c(base, 250'000'000, -100.0);
  const Nanos target = c.now_ns() + 3 * kNanosPerSecond;
  c.sleep_until_ns(target);
  EXPECT_GE(c.now_ns(), target);
  // It went no further than needed: one base nanosecond earlier is short of the target.
  EXPECT_LT(c.to_skewed_ns(base.now_ns() - 1), target);
  // 3 s on a clock running 100 ppm slow takes 3 s / (1 - 100e-6) = 3.000300030003 s of base
  // time, i.e. 3'000'300'030 ns (the next nanosecond would overshoot: 0.003 ns is rounding).
  EXPECT_EQ(base.now_ns() - 1'000'000'000, 3'000'300'030);
}

TEST(SkewedClock, SetOffsetSteps) {
  ManualClock base(10 * kNanosPerSecond);
  SkewedClock c(base, 0, 0.0);
  EXPECT_EQ(c.now_ns(), 10 * kNanosPerSecond);
  c.set_offset_ns(-2 * kNanosPerSecond);
  EXPECT_EQ(c.now_ns(), 8 * kNanosPerSecond);
  EXPECT_EQ(c.offset_ns(), -2 * kNanosPerSecond);
  EXPECT_EQ(c.drift_ppm(), 0.0);
}

TEST(SkewedClock, RejectsANonPositiveRate) {
  ManualClock base;
  EXPECT_THROW(SkewedClock(base, 0, -1e6), std::invalid_argument);
  EXPECT_THROW(SkewedClock(base, 0, -2e6), std::invalid_argument);
  EXPECT_NO_THROW(SkewedClock(base, 0, -999'999.0));
}

}  // namespace
}  // namespace sigtrack::clock

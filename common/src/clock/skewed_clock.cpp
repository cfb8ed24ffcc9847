#include "sigtrack/clock/skewed_clock.hpp"

#include <cmath>
#include <stdexcept>

namespace sigtrack::clock {

SkewedClock::SkewedClock(Clock& base, Nanos offset_ns, double drift_ppm)
    : base_(base), offset_ns_(offset_ns), drift_ppm_(drift_ppm) {
  if (!(1.0 + drift_ppm * 1e-6 > 0.0)) {
    throw std::invalid_argument("SkewedClock: drift_ppm must keep the clock rate positive");
  }
}

Nanos SkewedClock::to_skewed_ns(Nanos base_ns) const {
  // Only the small drift term goes through double, so the integer part stays exact even for
  // base readings far beyond 2^53 ns.
  const auto drift_ns =
      static_cast<Nanos>(std::llround(drift_ppm_ * 1e-6 * static_cast<double>(base_ns)));
  return offset_ns_ + base_ns + drift_ns;
}

Nanos SkewedClock::to_base_ns(Nanos skewed_ns) const {
  const double rate = 1.0 + drift_ppm_ * 1e-6;
  const Nanos d = skewed_ns - offset_ns_;
  // d / rate = d - d * (rate - 1) / rate, again with only the small correction in double.
  Nanos base = d - static_cast<Nanos>(std::llround(static_cast<double>(d) * (rate - 1.0) / rate));
  // Rounding can leave us one or two nanoseconds off: settle on the earliest base time whose
  // reading reaches skewed_ns (the reading is non-decreasing in base time).
  while (to_skewed_ns(base) < skewed_ns) ++base;
  while (to_skewed_ns(base - 1) >= skewed_ns) --base;
  return base;
}

void SkewedClock::sleep_until_ns(Nanos t) { base_.sleep_until_ns(to_base_ns(t)); }

}  // namespace sigtrack::clock

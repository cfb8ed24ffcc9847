#include <chrono>
#include <thread>

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::clock {

Nanos SteadyClock::now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyClock::sleep_until_ns(Nanos t) {
  const auto deadline = std::chrono::steady_clock::time_point(std::chrono::nanoseconds(t));
  std::this_thread::sleep_until(deadline);
}

SteadyClock& SteadyClock::instance() {
  static SteadyClock clock;
  return clock;
}

}  // namespace sigtrack::clock

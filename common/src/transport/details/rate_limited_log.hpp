#pragma once
// Rate limiting for repeated warnings (spdlog's idea): a flood of identical drops or protocol
// errors logs once per period, not once per frame.

#include <atomic>
#include <chrono>

namespace sigtrack::transport::details {

class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::steady_clock::duration period) : period_(period) {}
  // True at most once per period (thread-safe).
  bool should_log() {
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    auto last = last_.load(std::memory_order_relaxed);
    if (last != 0 && now - last < period_.count()) return false;
    return last_.compare_exchange_strong(last, now, std::memory_order_relaxed);
  }

 private:
  std::chrono::steady_clock::duration period_;
  std::atomic<std::chrono::steady_clock::rep> last_{0};
};

}  // namespace sigtrack::transport::details

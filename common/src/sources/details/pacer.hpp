#pragma once
// Plays a recording at its own pace against the injected clock: media time t (after the first
// read's media time) is released no earlier than t after the first read's wall time. With a
// ManualClock the sleep is a jump, so paced tests run instantly. Pace::kFast never waits.

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sources::details {

class Pacer {
 public:
  Pacer(Pace pace, clock::Clock& clock) : pace_(pace), clock_(&clock) {}

  // Ties media time `media_ns` to now; only the first call counts.
  void anchor(clock::Nanos media_ns) {
    if (pace_ == Pace::kFast || anchored_) return;
    anchored_ = true;
    wall_origin_ns_ = clock_->now_ns();
    media_origin_ns_ = media_ns;
  }

  // Blocks until media time `media_ns` is due (anchors first if nothing did).
  void wait_until(clock::Nanos media_ns) {
    if (pace_ == Pace::kFast) return;
    anchor(media_ns);
    clock_->sleep_until_ns(wall_origin_ns_ + (media_ns - media_origin_ns_));
  }

 private:
  Pace pace_;
  clock::Clock* clock_;
  bool anchored_ = false;
  clock::Nanos wall_origin_ns_ = 0;
  clock::Nanos media_origin_ns_ = 0;
};

}  // namespace sigtrack::sources::details

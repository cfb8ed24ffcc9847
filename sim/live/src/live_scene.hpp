#pragma once
// What the live audio source (live_audio_source.cpp) and the live cameras (live_sources.cpp)
// share: the scene of a sim: URI, the scene clock, the body's motion (closed or open loop).

#include <algorithm>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/scene_audio.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sim::details {

namespace fs = std::filesystem;
using clock::Nanos;
using sources::InputUri;
using sources::Pace;
using sources::SourceError;

// A scene for a sim: input; every failure a SourceError that names the file.
inline Scene load_live_scene(const InputUri& uri) {
  if (uri.scheme != InputUri::Scheme::kSim) {
    throw SourceError(uri.text + " is not a sim: input (sim:SCENE.yaml)");
  }
  const fs::path path = uri.target;
  if (path.empty()) throw SourceError(uri.text + ": no scene file given (sim:SCENE.yaml)");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw SourceError("sim: scene file " + path.string() + " does not exist or is not a file");
  }
  try {
    return load_scene(path);
  } catch (const std::exception& e) {
    // A ConfigError's message already starts with file:line: key.
    throw SourceError("sim: cannot load scene " + path.string() + ": " + e.what());
  }
}

// Scene time on the injected clock (see live_audio_source.hpp).
class SceneClock {
 public:
  SceneClock(clock::Clock& clock, std::optional<Nanos> start_ns, Pace pace)
      : clock_(&clock), requested_start_ns_(start_ns), pace_(pace) {}

  // Fixes the start at the first call; returns how far the present is past the start (0 in fast
  // mode and before the start): where a realtime source joins the scene.
  Nanos begin() {
    if (!started_) {
      start_ns_ = requested_start_ns_.value_or(clock_->now_ns());
      started_ = true;
    }
    if (pace_ == Pace::kFast) return 0;
    return std::max<Nanos>(0, clock_->now_ns() - start_ns_);
  }
  Nanos start_ns() const { return start_ns_; }
  Nanos capture_ns(double scene_time_s) const {
    return start_ns_ + static_cast<Nanos>(std::llround(scene_time_s * clock::kNanosPerSecond));
  }
  void wait_until(Nanos capture_ns) {
    if (pace_ == Pace::kRealtime) clock_->sleep_until_ns(capture_ns);
  }
  Pace pace() const { return pace_; }

 private:
  clock::Clock* clock_;
  std::optional<Nanos> requested_start_ns_;
  Pace pace_;
  bool started_ = false;
  Nanos start_ns_ = 0;
};

// Closed loop once the motor has spoken, the scene's key-frames before.
inline BodyMotion body_motion(const Scene& scene, const BodyYawFeed* feed, Nanos capture_ns,
                              double scene_time_s) {
  if (feed != nullptr) {
    if (const auto m = feed->motion_at(capture_ns)) return *m;
  }
  return {body_yaw_at(scene, scene_time_s), body_yaw_rate_at(scene, scene_time_s)};
}

inline std::string loop_name(const BodyYawFeed* feed) {
  return feed != nullptr ? "body yaw from motor state" : "open loop";
}

}  // namespace sigtrack::sim::details

#pragma once
// Hand-built stream snapshots for the attention tests: streams by id, kind, world azimuth and
// state, snapshots on association's 100 ms sync grid, and the shipped config/attention.yaml.

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "sigtrack/attention/attention_config.hpp"
#include "sigtrack/attention/focus_controller.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::attention::testing {

inline constexpr Nanos kTick_ns = 100'000'000;  // association's sync interval (paper 1 §4.3)

inline Nanos at_s(double t_s) { return static_cast<Nanos>(t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5)); }

inline std::filesystem::path source_dir() {
  const char* d = std::getenv("SIGTRACK_SOURCE_DIR");
  if (d == nullptr) throw std::runtime_error("SIGTRACK_SOURCE_DIR is not set (run through ctest)");
  return d;
}

// The numbers the program runs with: config/attention.yaml as shipped.
inline AttentionConfig shipped_config() {
  const auto doc = config::ConfigDocument::from_file(source_dir() / "config" / "attention.yaml");
  return load_attention_config(doc.root().section("attention"));
}

// A stream whose events span `span_s` up to `last_s` (established unless span_s is short).
inline v1::Stream stream(std::uint64_t id, v1::StreamKind kind, double azimuth_deg,
                         std::initializer_list<std::uint64_t> members = {},
                         v1::StreamState state = v1::STREAM_ACTIVE, double last_s = 100.0,
                         double span_s = 1.0) {
  v1::Stream s;
  s.set_id(id);
  s.set_kind(kind);
  s.set_azimuth_deg(azimuth_deg);
  s.set_state(state);
  for (const auto m : members) s.add_member_ids(m);
  s.set_last_event_time_ns(at_s(last_s));
  s.set_start_time_ns(at_s(last_s - span_s));
  return s;
}
inline v1::Stream sound(std::uint64_t id, double az, v1::StreamState st = v1::STREAM_ACTIVE) {
  return stream(id, v1::STREAM_SOUND, az, {}, st);
}
inline v1::Stream face(std::uint64_t id, double az, v1::StreamState st = v1::STREAM_ACTIVE) {
  return stream(id, v1::STREAM_FACE, az, {}, st);
}
inline v1::Stream speaker(std::uint64_t id, v1::StreamState st = v1::STREAM_ACTIVE) {
  return stream(id, v1::STREAM_SPEAKER, 0.0, {}, st);
}
inline v1::Stream association(std::uint64_t id, double az,
                              std::initializer_list<std::uint64_t> members) {
  return stream(id, v1::STREAM_ASSOCIATION, az, members);
}

// The same stream before its events span min_stream_span_ms: seen, not yet attendable. A stream
// first seen like this before a focus is taken counts as older than that focus.
inline v1::Stream young(v1::Stream s) {
  s.set_start_time_ns(s.last_event_time_ns() - 50'000'000);
  return s;
}

inline v1::StreamSnapshot snapshot(double t_s, std::vector<v1::Stream> streams,
                                   double body_yaw_deg = 0.0) {
  v1::StreamSnapshot s;
  s.mutable_header()->set_capture_time_ns(at_s(t_s));
  s.set_body_yaw_deg(body_yaw_deg);
  for (auto& st : streams) *s.add_streams() = std::move(st);
  return s;
}

// Feeds the same streams every tick from t0_s up to (and including) t1_s; returns the last
// decision.
inline FocusDecision hold_scene(FocusController& c, double t0_s, double t1_s,
                                const std::vector<v1::Stream>& streams, double body_yaw_deg = 0.0,
                                std::vector<FocusDecision>* all = nullptr) {
  FocusDecision d;
  for (Nanos t = at_s(t0_s); t <= at_s(t1_s); t += kTick_ns) {
    d = c.decide(snapshot(static_cast<double>(t) / 1e9, streams, body_yaw_deg), t);
    if (all != nullptr) all->push_back(d);
  }
  return d;
}

}  // namespace sigtrack::attention::testing

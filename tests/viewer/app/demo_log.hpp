#pragma once
// A small synthetic event log in the spirit of paper 1's Fig. 5 for the viewer's end-to-end
// tests: two people, A and B, around the robot; A talks first, then B; the body turns to A, then
// to B; sound, face and stereo events in the body frame, stream snapshots (single streams, an
// association stream, the focus) in the world frame, motor states and node status. Every
// quantity is written from the scenario's own truth below, so tests can check pixels against it.

#include <algorithm>
#include <cmath>
#include <string>

#include "sigtrack/eventlog/event_log.hpp"

namespace sigtrack::viewer::test {

struct DemoScenario {
  double duration_s = 2.0;
  // A walks from +40° to +10° (world) at 1.2 m; B stands at -50° at 1.8 m.
  double a_start_deg = 40, a_end_deg = 10, a_distance_m = 1.2;
  double b_deg = -50, b_distance_m = 1.8;
  double camera_fov_deg = 60;

  double a_deg(double t) const { return a_start_deg + (a_end_deg - a_start_deg) * t / duration_s; }
  bool a_talks(double t) const { return t >= 0.1 * duration_s && t < 0.55 * duration_s; }
  bool b_talks(double t) const { return t >= 0.5 * duration_s; }
  // The body turns to A in the first fifth, then to B after 60 % of the run (60°/s at most).
  double body_yaw(double t) const {
    const double target = t < 0.6 * duration_s ? a_deg(t) : b_deg;
    const double start = t < 0.6 * duration_s ? 0.0 : a_deg(0.6 * duration_s);
    const double t0 = t < 0.6 * duration_s ? 0.0 : 0.6 * duration_s;
    const double max_turn = 60.0 * (t - t0);
    const double d = target - start;
    return start + std::clamp(d, -max_turn, max_turn);
  }
  bool seen(double world_deg, double t) const {
    return std::abs(world_deg - body_yaw(t)) <= camera_fov_deg / 2;
  }
};

inline clock::Nanos ns(double s) { return static_cast<clock::Nanos>(std::llround(s * 1e9)); }

inline void header(v1::Header* h, const std::string& node, std::uint64_t seq, double t) {
  h->set_node(node);
  h->set_sequence(seq);
  h->set_capture_time_ns(ns(t));
  h->set_local_capture_time_ns(ns(t));
}

inline void label(v1::Stream* s, const std::string& name, double p) {
  auto* l = s->add_labels();
  l->set_name(name);
  l->set_probability(p);
}

// Writes the scenario as a log (.jsonl or .siglog by extension); events every 100 ms from 0 to
// duration_s inclusive. Returns the number of events written.
inline std::uint64_t write_demo_log(const std::string& path, const DemoScenario& sc = {}) {
  auto w = eventlog::open_log_writer(path);
  std::uint64_t seq = 0;
  const int steps = static_cast<int>(std::lround(sc.duration_s / 0.1));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * 0.1;
    const double yaw = sc.body_yaw(t);
    const double a = sc.a_deg(t);
    v1::MotorState m;
    header(m.mutable_header(), "motor", ++seq, t);
    m.set_body_yaw_deg(yaw);
    m.set_mode(v1::MOTOR_TRACKING);
    eventlog::write_event(*w, ns(t), m);

    const auto sound = [&](double world_deg, double f0) {
      v1::SoundEvent e;
      header(e.mutable_header(), "sound", ++seq, t);
      e.set_f0_hz(f0);
      auto* c = e.add_candidates();
      c->set_azimuth_deg(world_deg - yaw);  // body frame
      c->set_belief(0.9);
      eventlog::write_event(*w, ns(t), e);
    };
    if (sc.a_talks(t)) sound(a, 180);
    if (sc.b_talks(t)) sound(sc.b_deg, 120);

    const bool a_seen = sc.seen(a, t);
    const bool b_seen = sc.seen(sc.b_deg, t);
    if (k % 2 == 0) {
      v1::FaceFrame f;
      header(f.mutable_header(), "face", ++seq, t);
      v1::StereoFrame st;
      header(st.mutable_header(), "stereo", ++seq, t);
      const auto add = [&](double world_deg, double dist, const char* name) {
        auto* face = f.add_faces();
        face->set_azimuth_deg(world_deg - yaw);
        face->set_distance_m(dist);
        auto* id = face->add_ids();
        id->set_name(name);
        id->set_probability(0.8);
        auto* o = st.add_objects();
        o->set_azimuth_deg(world_deg - yaw);
        o->set_distance_m(dist + 0.05);
      };
      if (a_seen) add(a, sc.a_distance_m, "A");
      if (b_seen) add(sc.b_deg, sc.b_distance_m, "B");
      eventlog::write_event(*w, ns(t), f);
      eventlog::write_event(*w, ns(t), st);
    }

    v1::StreamSnapshot snap;
    header(snap.mutable_header(), "association", ++seq, t);
    snap.set_body_yaw_deg(yaw);
    const auto stream = [&](std::uint64_t id, v1::StreamKind kind, double az, double dist) {
      auto* s = snap.add_streams();
      s->set_id(id);
      s->set_kind(kind);
      s->set_azimuth_deg(az);
      s->set_distance_m(dist);
      s->set_state(v1::STREAM_ACTIVE);
      return s;
    };
    if (sc.a_talks(t)) stream(1, v1::STREAM_SOUND, a, 0)->set_f0_hz(180);
    if (sc.b_talks(t)) stream(2, v1::STREAM_SOUND, sc.b_deg, 0)->set_f0_hz(120);
    if (a_seen) label(stream(3, v1::STREAM_FACE, a, sc.a_distance_m), "A", 0.8);
    if (b_seen) label(stream(4, v1::STREAM_FACE, sc.b_deg, sc.b_distance_m), "B", 0.8);
    std::uint64_t focus = 0;
    if (a_seen && sc.a_talks(t)) {
      auto* as = stream(10, v1::STREAM_ASSOCIATION, a, sc.a_distance_m);
      label(as, "A", 0.9);
      as->add_member_ids(1);
      as->add_member_ids(3);
      focus = 10;
    }
    if (b_seen && sc.b_talks(t)) {
      auto* bs = stream(11, v1::STREAM_ASSOCIATION, sc.b_deg, sc.b_distance_m);
      label(bs, "B", 0.9);
      bs->add_member_ids(2);
      bs->add_member_ids(4);
      focus = 11;
    }
    if (focus == 0) focus = sc.b_talks(t) ? 2 : (sc.a_talks(t) ? 1 : 0);  // sound-only stream
    snap.set_focus_stream_id(focus);
    eventlog::write_event(*w, ns(t), snap);

    if (k % 10 == 0) {  // node status once a second
      for (const char* node : {"sound", "face", "stereo", "association", "motor"}) {
        v1::NodeStatus s;
        header(s.mutable_header(), node, ++seq, t);
        s.set_cycle_time_ms(std::string(node) == "sound" ? 4.2 : 11.0);
        s.set_events_published(static_cast<std::uint64_t>(k) * 10);
        s.set_clock_offset_ms(std::string(node) == "association" ? 0.0 : 0.35);
        s.set_clock_uncertainty_ms(0.1);
        s.set_clock_synced(true);
        eventlog::write_event(*w, ns(t), s);
      }
    }
  }
  w->close();
  return seq;
}

}  // namespace sigtrack::viewer::test

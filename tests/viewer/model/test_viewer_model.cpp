// The view state: body -> world frame with the body yaw of the capture time, stream histories
// pruned to the chart's window, ended streams left out, latest node status.
#include <gtest/gtest.h>

#include "sigtrack/viewer/viewer_model.hpp"

namespace sigtrack::viewer {
namespace {

constexpr Nanos kMs = 1'000'000;

v1::MotorState motor(Nanos t, double yaw) {
  v1::MotorState m;
  m.mutable_header()->set_capture_time_ns(t);
  m.set_body_yaw_deg(yaw);
  return m;
}

v1::Stream stream(std::uint64_t id, v1::StreamKind kind, double az,
                  v1::StreamState state = v1::STREAM_ACTIVE) {
  v1::Stream s;
  s.set_id(id);
  s.set_kind(kind);
  s.set_azimuth_deg(az);
  s.set_state(state);
  return s;
}

TEST(ViewerModel, SoundEventGoesToWorldFrameWithTheBodyYawOfItsCaptureTime) {
  ViewerModel model{ViewerConfig{}};
  model.on_motor_state(motor(1000 * kMs, 30.0));
  model.on_motor_state(motor(2000 * kMs, 60.0));
  v1::SoundEvent e;
  e.mutable_header()->set_capture_time_ns(1500 * kMs);  // body at 30° then (latest before)
  auto* c = e.add_candidates();
  c->set_azimuth_deg(20.0);
  c->set_belief(0.9);
  model.on_sound(e);
  ASSERT_EQ(model.state().recent.size(), 1u);
  EXPECT_DOUBLE_EQ(model.state().recent[0].azimuth_deg, 50.0);  // 20 + 30
  EXPECT_DOUBLE_EQ(model.state().body_yaw_deg, 60.0);           // newest
  EXPECT_EQ(model.state().now_ns, 2000 * kMs);
}

TEST(ViewerModel, FaceAzimuthWrapsAcrossTheBack) {
  ViewerModel model{ViewerConfig{}};
  model.on_motor_state(motor(0, 170.0));
  v1::FaceFrame f;
  f.mutable_header()->set_capture_time_ns(10 * kMs);
  auto* face = f.add_faces();
  face->set_azimuth_deg(20.0);
  face->set_distance_m(1.2);
  auto* id = face->add_ids();
  id->set_name("alice");
  id->set_probability(0.8);
  model.on_faces(f);
  ASSERT_EQ(model.state().recent.size(), 1u);
  EXPECT_DOUBLE_EQ(model.state().recent[0].azimuth_deg, -170.0);  // 190 wrapped
  EXPECT_EQ(model.state().recent[0].name, "alice");
  EXPECT_DOUBLE_EQ(model.state().recent[0].distance_m, 1.2);
}

TEST(ViewerModel, SnapshotKeepsLiveStreamsAndTheirHistory) {
  ViewerConfig cfg;
  cfg.stream.history_ms = 1000;
  ViewerModel model{cfg};
  for (int i = 0; i < 5; ++i) {
    v1::StreamSnapshot s;
    s.mutable_header()->set_capture_time_ns(i * 100 * kMs);
    *s.add_streams() = stream(1, v1::STREAM_SOUND, 10.0 + i);
    *s.add_streams() = stream(2, v1::STREAM_FACE, -30.0, v1::STREAM_ENDED);
    s.set_focus_stream_id(1);
    s.set_body_yaw_deg(5.0);
    model.on_snapshot(s);
  }
  const auto& st = model.state();
  ASSERT_EQ(st.streams.size(), 1u);  // the ended face stream is not drawn
  EXPECT_EQ(st.streams[0].id(), 1u);
  ASSERT_EQ(st.tracks.count(1), 1u);
  EXPECT_EQ(st.tracks.at(1).samples.size(), 5u);
  EXPECT_DOUBLE_EQ(st.tracks.at(1).samples.back().azimuth_deg, 14.0);
  EXPECT_EQ(st.focus_history.size(), 5u);
  EXPECT_DOUBLE_EQ(st.body_yaw_deg, 5.0);
  // 1.35 s: samples before 0.35 s fall out of the 1 s window (0, 100, 200, 300 ms).
  model.advance_to(1350 * kMs);
  EXPECT_EQ(model.state().tracks.at(1).samples.size(), 1u);
  model.advance_to(2000 * kMs);
  EXPECT_EQ(model.state().tracks.count(1), 0u);
}

TEST(ViewerModel, RawEventsExpireAfterTheirHoldTime) {
  ViewerConfig cfg;
  cfg.radar.sound_event_hold_ms = 300;
  ViewerModel model{cfg};
  v1::SoundEvent e;
  e.mutable_header()->set_capture_time_ns(1000 * kMs);
  e.add_candidates()->set_azimuth_deg(0);
  model.on_sound(e);
  model.advance_to(1300 * kMs);
  EXPECT_EQ(model.state().recent.size(), 1u);  // exactly at the hold time: still shown
  model.advance_to(1301 * kMs);
  EXPECT_EQ(model.state().recent.size(), 0u);
}

TEST(ViewerModel, TimeNeverRunsBackwards) {
  ViewerModel model{ViewerConfig{}};
  model.advance_to(5000 * kMs);
  model.on_motor_state(motor(1000 * kMs, 10.0));  // a late event
  EXPECT_EQ(model.state().now_ns, 5000 * kMs);
  EXPECT_DOUBLE_EQ(model.state().body_yaw_deg, 10.0);
}

TEST(ViewerModel, NodeStatusKeepsTheLatestPerNode) {
  ViewerModel model{ViewerConfig{}};
  v1::NodeStatus a;
  a.mutable_header()->set_node("sound");
  a.mutable_header()->set_capture_time_ns(2000 * kMs);
  a.set_cycle_time_ms(12.5);
  v1::NodeStatus old = a;
  old.mutable_header()->set_capture_time_ns(1000 * kMs);
  old.set_cycle_time_ms(99);
  EXPECT_TRUE(model.on_event(a));
  EXPECT_TRUE(model.on_event(old));
  ASSERT_EQ(model.state().nodes.count("sound"), 1u);
  EXPECT_DOUBLE_EQ(model.state().nodes.at("sound").status.cycle_time_ms(), 12.5);
  EXPECT_FALSE(model.on_event(v1::Heartbeat{}));  // not an event
}

TEST(ViewerModel, WrapDeg) {
  EXPECT_DOUBLE_EQ(wrap_deg(190), -170);
  EXPECT_DOUBLE_EQ(wrap_deg(-180), 180);
  EXPECT_DOUBLE_EQ(wrap_deg(540), 180);
  EXPECT_DOUBLE_EQ(wrap_deg(-45), -45);
}

}  // namespace
}  // namespace sigtrack::viewer

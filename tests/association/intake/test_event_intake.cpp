// The short-term memory with the processing delay (paper 1 §4.3, paper 2 §3.5): events handed on
// in capture-time order once their time is processed; late events inside the delay land in order,
// those outside are dropped and counted; the world frame from the body yaw at capture time.
#include <gtest/gtest.h>

#include <cmath>

#include "sigtrack/association/event_intake.hpp"

namespace sigtrack::association {
namespace {

Nanos ms(double v) { return ms_to_ns(v); }

Observation located(Modality m, double t_ms, double body_az) {
  Observation o;
  o.modality = m;
  o.time_ns = ms(t_ms);
  o.body_azimuth_deg = body_az;
  o.f0_hz = m == Modality::kSound ? 150.0 : 0.0;
  return o;
}

TEST(EventIntake, HandsOnInCaptureTimeOrderWhateverTheArrivalOrder) {
  EventIntake in;
  in.add_motor_state(0, 0.0);
  in.add_motor_state(ms(1000), 0.0);
  // A slow face node's event arrives after the sound events captured later than it.
  in.add(located(Modality::kSound, 300, 1));
  in.add(located(Modality::kSound, 330, 2));
  in.add(located(Modality::kFace, 150, 3));
  in.add(located(Modality::kSound, 270, 4));
  std::vector<Observation> out;
  in.release_until(ms(300), out);
  ASSERT_EQ(out.size(), 3U);  // 150, 270, 300; 330 is not due yet
  EXPECT_EQ(out[0].time_ns, ms(150));
  EXPECT_EQ(out[1].time_ns, ms(270));
  EXPECT_EQ(out[2].time_ns, ms(300));
  EXPECT_EQ(in.pending(), 1U);
}

// The node releases up to now - delay (200 ms). An event 190 ms late is inside the delay and
// is processed in order; one 210 ms late comes after its time was processed: dropped, counted.
TEST(EventIntake, LateEventInsideTheDelayLandsInOrderOutsideIsDroppedAndCounted) {
  IntakeSettings s;
  s.delay_ms = 200;
  EventIntake in(s);
  std::vector<Observation> out;
  // now = 1190 ms: processed up to 990 ms. The event captured at 1000 ms arrives now.
  in.release_until(ms(1190) - in.delay_ns(), out);
  EXPECT_TRUE(in.add(located(Modality::kSound, 1000, 0)));
  in.release_until(ms(1300) - in.delay_ns(), out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].time_ns, ms(1000));
  EXPECT_EQ(in.stats().too_late, 0U);

  // now = 1410 ms: processed up to 1210 ms; an event captured at 1200 ms arrives now.
  in.release_until(ms(1410) - in.delay_ns(), out);
  EXPECT_FALSE(in.add(located(Modality::kSound, 1200, 0)));
  EXPECT_EQ(in.stats().too_late, 1U);
  // A frame of three faces that late counts three.
  v1::FaceFrame f;
  f.mutable_header()->set_capture_time_ns(ms(1100));
  for (int i = 0; i < 3; ++i) f.add_faces()->set_azimuth_deg(i);
  EXPECT_FALSE(in.add(f));
  EXPECT_EQ(in.stats().too_late, 4U);
  in.release_until(ms(2000), out);
  EXPECT_EQ(out.size(), 1U);  // nothing dropped came through
}

// The body turns at 30 deg/s while the events wait in the memory; the motor state after an
// event arrives after the event itself. World = body + yaw at the capture time.
TEST(EventIntake, MotorYawChangingDuringTheWindowUsesTheYawAtCaptureTime) {
  EventIntake in;
  std::vector<Observation> out;
  in.add(located(Modality::kSound, 150, 10.0));  // yaw(150 ms) = 4.5 deg
  in.add(located(Modality::kFace, 230, -20.0));  // yaw(230 ms) = 6.9 deg
  for (int k = 0; k <= 5; ++k) in.add_motor_state(ms(100.0 * k), 30.0 * 0.1 * k);
  in.release_until(ms(400), out);
  ASSERT_EQ(out.size(), 2U);
  // Linear ramp, line through the bracketing states: exact up to rounding.
  EXPECT_NEAR(out[0].azimuth_deg, 14.5, 1e-9);
  EXPECT_NEAR(out[0].body_yaw_deg, 4.5, 1e-9);
  EXPECT_NEAR(out[1].azimuth_deg, -13.1, 1e-9);
  EXPECT_FALSE(out[0].yaw_flagged);
  EXPECT_EQ(in.stats().yaw_flagged, 0U);
}

TEST(EventIntake, WorldAzimuthWrapsAt180) {
  EventIntake in;
  in.add_motor_state(0, 170.0);
  in.add_motor_state(ms(200), 170.0);
  in.add(located(Modality::kStereo, 100, 30.0));
  std::vector<Observation> out;
  in.release_until(ms(200), out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_NEAR(out[0].azimuth_deg, -160.0, 1e-9);
}

TEST(EventIntake, MotorStatesOlderThanTheMemoryAreForgotten) {
  EventIntake in;  // 2 s memory
  for (int k = 0; k <= 100; ++k) in.add_motor_state(ms(100.0 * k), 0.0);
  std::vector<Observation> out;
  in.release_until(ms(10000), out);
  // States from 8 s on (20 of them plus the one before the cut) remain, not all 101.
  EXPECT_LE(in.body_yaw().size(), 22U);
  EXPECT_GE(in.body_yaw().size(), 20U);
}

TEST(EventIntake, SpeakerEventsHaveNoLocationAndKeepTheirNames) {
  EventIntake in;
  v1::SpeakerEvent e;
  e.mutable_header()->set_capture_time_ns(ms(100));
  auto* id = e.add_speakers();
  id->set_name("mr_a");
  id->set_probability(0.7);
  ASSERT_TRUE(in.add(e));
  std::vector<Observation> out;
  in.release_until(ms(100), out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_FALSE(out[0].located());
  ASSERT_EQ(out[0].labels.size(), 1U);
  EXPECT_EQ(out[0].labels[0].name, "mr_a");
  EXPECT_EQ(in.stats().yaw_flagged, 0U);  // no location: no yaw needed
}

// Candidates on a 5° grid with a Gaussian belief around 7.3° (width 10°): the parabola through
// the log beliefs of the best and its neighbours has its vertex at 7.3° exactly.
TEST(SoundDirection, InterpolatesTheGridPeak) {
  v1::SoundEvent e;
  std::vector<std::pair<double, double>> c;
  for (double az = -90; az <= 90; az += 5) {
    const double z = (az - 7.3) / 10.0;
    c.emplace_back(az, std::exp(-0.5 * z * z));
  }
  std::sort(c.begin(), c.end(), [](auto& a, auto& b) { return a.second > b.second; });
  for (const auto& [az, b] : c) {
    auto* k = e.add_candidates();
    k->set_azimuth_deg(az);
    k->set_belief(b);
  }
  EXPECT_NEAR(sound_event_azimuth_deg(e, 5.0), 7.3, 1e-9);
  EXPECT_DOUBLE_EQ(sound_event_azimuth_deg(e, 0.0), 5.0);  // off: the best candidate
  v1::SoundEvent none;
  EXPECT_TRUE(std::isnan(sound_event_azimuth_deg(none, 5.0)));
}

// A sound event sig-sound heard while the motor ran (motor_noise): dropped and counted when the
// settings say so, kept by default, kept but marked as one that may not start a stream with join
// (config/association.yaml, for two ears; the formation's part is in test_stream_formation).
TEST(EventIntake, SoundHeardWhileTheMotorRanIsDroppedOnlyWhenAsked) {
  v1::SoundEvent e;
  e.mutable_header()->set_capture_time_ns(ms(300));
  e.set_f0_hz(150.0);
  auto* c = e.add_candidates();
  c->set_azimuth_deg(20.0);
  c->set_belief(0.9);
  e.set_motor_noise(true);
  using MotorNoiseSound = IntakeSettings::MotorNoiseSound;
  for (const auto mode : {MotorNoiseSound::kKeep, MotorNoiseSound::kJoin, MotorNoiseSound::kDrop}) {
    const bool drop = mode == MotorNoiseSound::kDrop;
    IntakeSettings settings;
    EXPECT_EQ(settings.sound_motor_noise, MotorNoiseSound::kKeep);  // the library's default
    settings.sound_motor_noise = mode;
    EventIntake in(settings);
    in.add_motor_state(0, 0.0);
    in.add_motor_state(ms(1000), 0.0);
    EXPECT_EQ(in.add(e), !drop);
    auto quiet = e;
    quiet.set_motor_noise(false);
    EXPECT_TRUE(in.add(quiet));  // heard at rest: always taken
    EXPECT_EQ(in.stats().motor_noise, drop ? 1U : 0U);
    EXPECT_EQ(in.stats().accepted, drop ? 1U : 2U);
    std::vector<Observation> out;
    in.release_until(ms(2000), out);
    ASSERT_EQ(out.size(), drop ? 1U : 2U);
    // Equal capture times keep their arrival order: the motor's first, then the quiet one.
    if (!drop) {
      EXPECT_EQ(out.front().joins_only, mode == MotorNoiseSound::kJoin);
    }
    EXPECT_FALSE(out.back().joins_only);
  }
}

}  // namespace
}  // namespace sigtrack::association

// The stream snapshot of every sync tick: ids, kinds, members, position, labels, age, state, and
// the intake's counters.
#include <gtest/gtest.h>

#include <set>

#include "../support/driver.hpp"

namespace sigtrack::association {
namespace {

using testing::Driver;
using testing::face;
using testing::of_kind;
using testing::s_to_ns;
using testing::sound;

TEST(Snapshot, OnePerSyncTickWithEveryStreamsFields) {
  Driver d;
  d.every(0.0, 2.0, 0.03, [](double t) { return sound(t, 20.0); });
  d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 21.0, 1.5, "mr_a"); });
  d.process_until(1.95);
  // Ticks every 100 ms from the first processed time: 0.0 .. 1.9.
  ASSERT_EQ(d.snapshots().size(), 20U);
  for (std::size_t i = 0; i < d.snapshots().size(); ++i)
    EXPECT_EQ(d.snapshots()[i].header().capture_time_ns(), s_to_ns(0.1 * static_cast<double>(i)));
  const auto& s = d.last();
  const auto faces = of_kind(s, v1::STREAM_FACE);
  ASSERT_EQ(faces.size(), 1U);
  const auto& f = faces[0];
  EXPECT_NEAR(f.azimuth_deg(), 21.0, 1e-6);
  EXPECT_TRUE(f.has_distance());
  EXPECT_NEAR(f.distance_m(), 1.5, 1e-6);
  EXPECT_TRUE(f.has_elevation());
  ASSERT_GE(f.labels_size(), 1);
  EXPECT_EQ(f.labels(0).name(), "mr_a");
  EXPECT_NEAR(f.age_ms(), 1900.0, 1e-6);
  EXPECT_EQ(f.state(), v1::STREAM_ACTIVE);
  const auto sounds = of_kind(s, v1::STREAM_SOUND);
  ASSERT_EQ(sounds.size(), 1U);
  EXPECT_FALSE(sounds[0].has_distance() && sounds[0].association_id() == 0);
  EXPECT_NEAR(sounds[0].f0_hz(), 150.0, 1e-6);
  const auto a = of_kind(s, v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].member_ids_size(), 2);
  EXPECT_EQ(a[0].labels(0).name(), "mr_a");
  // The last snapshot is the tick at 1.9 s: sound events 0 .. 1.89 s (64), faces 0 .. 1.8 s (13).
  EXPECT_EQ(s.events_processed(), 64U + 13U);
  EXPECT_EQ(s.too_late_events(), 0U);
}

// front_back_unresolved: a sound heard by a still body could be at its mirror behind the ears;
// once a face is associated with it, a camera sees it in front.
TEST(Snapshot, ASoundStreamSaysWhetherItsSideIsKnown) {
  Driver d;
  d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 20.0); });
  d.every(1.5, 3.0, 0.15, [](double t) { return face(t, 21.0, 1.5, "mr_a"); });
  d.process_until(1.45);
  auto sounds = of_kind(d.last(), v1::STREAM_SOUND);
  ASSERT_EQ(sounds.size(), 1U);
  EXPECT_TRUE(sounds[0].front_back_unresolved());
  d.process_until(2.95);  // associated (> 50 % of 1 s) by now
  sounds = of_kind(d.last(), v1::STREAM_SOUND);
  ASSERT_EQ(sounds.size(), 1U);
  EXPECT_NE(sounds[0].association_id(), 0U);
  EXPECT_FALSE(sounds[0].front_back_unresolved());
  for (const auto& f : of_kind(d.last(), v1::STREAM_FACE)) EXPECT_FALSE(f.front_back_unresolved());
  for (const auto& a : of_kind(d.last(), v1::STREAM_ASSOCIATION))
    EXPECT_FALSE(a.front_back_unresolved());
}

// With the sound heard while turning dropped, a turn would tell nothing: never asked for.
TEST(Snapshot, NoSideIsAskedForWhenTheSoundWhileTurningIsDropped) {
  AssociationSettings settings;
  settings.intake.sound_motor_noise = IntakeSettings::MotorNoiseSound::kDrop;
  Driver d(settings);
  d.every(0.0, 1.5, 0.03, [](double t) { return sound(t, 20.0); });
  d.process_until(1.45);
  const auto sounds = of_kind(d.last(), v1::STREAM_SOUND);
  ASSERT_EQ(sounds.size(), 1U);
  EXPECT_FALSE(sounds[0].front_back_unresolved());
}

TEST(Snapshot, TentativeStreamsAreCountedNotListed) {
  Driver d;
  d.add(sound(0.5, -50.0, 250.0));  // a lone false alarm
  d.process_until(0.6);
  EXPECT_TRUE(of_kind(d.last(), v1::STREAM_SOUND).empty());
  EXPECT_EQ(d.last().tentative_streams(), 1U);
}

TEST(Snapshot, AnEndedStreamAppearsOnceAsEnded) {
  Driver d;
  d.every(0.0, 0.5, 0.03, [](double t) { return sound(t, 0.0); });
  d.process_until(1.2);
  int ended = 0;
  for (const auto& snap : d.snapshots())
    for (const auto& st : snap.streams()) ended += st.state() == v1::STREAM_ENDED ? 1 : 0;
  EXPECT_EQ(ended, 1);
  EXPECT_TRUE(d.last().streams().empty());
}

// Ids are unique within every snapshot, also at the tick an association dissolves and hands its
// id to the member left.
TEST(Snapshot, IdsAreUniqueInEverySnapshot) {
  Driver d;
  d.every(0.0, 6.0, 0.03, [](double t) { return sound(t, 0.0); });
  d.every(0.0, 1.5, 0.15, [](double t) { return face(t, 2.0, 2.0, "mr_a"); });
  d.process_until(5.9);
  bool dissolved = false;
  for (const auto& snap : d.snapshots()) {
    std::set<std::uint64_t> ids;
    for (const auto& st : snap.streams()) EXPECT_TRUE(ids.insert(st.id()).second) << st.id();
  }
  dissolved = d.engine().stats().association.dissolved > 0;
  EXPECT_TRUE(dissolved);
}

}  // namespace
}  // namespace sigtrack::association

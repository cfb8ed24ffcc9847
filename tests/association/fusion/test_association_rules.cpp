// Association rules (paper 1 §4.3, paper 2 §3.5), one test per rule at its edge, on hand-built
// event sequences through the engine (delay, sync ticks and all).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/driver.hpp"

namespace sigtrack::association {
namespace {

using testing::Driver;
using testing::face;
using testing::of_kind;
using testing::sound;
using testing::speaker;
using testing::stereo;

constexpr double kPi = 3.14159265358979323846;
double across_deg(double metres, double distance_m) { return metres / distance_m * 180.0 / kPi; }

// Positions straight from the last event (no regression smoothing), so that the edges are exact.
AssociationSettings exact() {
  AssociationSettings s;
  s.formation.position_fit_ms = 0.0;
  s.formation.merge_duplicates = false;
  return s;
}

std::size_t associations(const v1::StreamSnapshot& s) {
  return of_kind(s, v1::STREAM_ASSOCIATION).size();
}

const v1::Stream* find(const v1::StreamSnapshot& snap, std::uint64_t id) {
  for (const auto& s : snap.streams())
    if (s.id() == id && s.state() != v1::STREAM_ENDED) return &s;
  return nullptr;
}

// Sound–Face: within ±10° for more than 50 % of 1 s. 9° associates, 11° never does.
TEST(LowerLevel, SoundFaceWithin10DegreesNot11) {
  for (const auto& [az, joins] : std::vector<std::pair<double, bool>>{{9.0, true}, {11.0, false}}) {
    Driver d(exact());
    d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 0.0); });
    d.every(0.0, 3.0, 0.15, [&](double t) { return face(t, az, 2.0, "mr_a"); });
    d.process_until(2.9);
    EXPECT_EQ(associations(d.last()), joins ? 1U : 0U) << az;
  }
}

TEST(LowerLevel, StereoSoundWithin10DegreesNot11) {
  for (const auto& [az, joins] :
       std::vector<std::pair<double, bool>>{{-9.0, true}, {-11.0, false}}) {
    Driver d(exact());
    d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 0.0); });
    d.every(0.0, 3.0, 0.05, [&](double t) { return stereo(t, az, 2.0); });
    d.process_until(2.9);
    EXPECT_EQ(associations(d.last()), joins ? 1U : 0U) << az;
  }
}

// Face–Stereo: within 10 cm. Across the line of sight at 2 m: 9 cm associates, 11 cm not.
TEST(LowerLevel, FaceStereoWithin10CentimetresNot11) {
  for (const auto& [m, joins] : std::vector<std::pair<double, bool>>{{0.09, true}, {0.11, false}}) {
    Driver d(exact());
    d.every(0.0, 3.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
    d.every(0.0, 3.0, 0.05, [&](double t) { return stereo(t, across_deg(m, 2.0), 2.0); });
    d.process_until(2.9);
    EXPECT_EQ(associations(d.last()), joins ? 1U : 0U) << m;
  }
}

// "this situation continues for more than 50% of a 1 sec period": with 10 ms sync ticks, a face
// close to the sound for 49 ticks of the last 100 is not associated; for 51 ticks it is. It sits
// 11° off (outside the ±10°) before, and moves to 0° (within its own 40 cm gate: 38 cm).
TEST(LowerLevel, CloseFor51PercentOfOneSecondAssociates49DoesNot) {
  for (const auto& [switch_s, joins] :
       std::vector<std::pair<double, bool>>{{1.015, false}, {0.995, true}}) {
    AssociationSettings s = exact();
    s.association.sync_interval_ms = 10.0;
    Driver d(s);
    d.every(0.0, 2.0, 0.01, [](double t) { return sound(t, 0.0); });
    d.every(0.0, 2.0, 0.01,
            [&](double t) { return face(t, t < switch_s ? 11.0 : 0.0, 2.0, "mr_a"); });
    d.process_until(1.5);
    EXPECT_EQ(associations(d.last()), joins ? 1U : 0U) << switch_s;
  }
}

// The same at the papers' 100 ms: 5 of 10 ticks (50 %) is not "more than 50 %", 6 of 10 is.
TEST(LowerLevel, FiveOfTenTicksIsNotMoreThanHalf) {
  for (const auto& [switch_s, joins] :
       std::vector<std::pair<double, bool>>{{1.05, false}, {0.95, true}}) {
    Driver d(exact());
    d.every(0.0, 2.0, 0.01, [](double t) { return sound(t, 0.0); });
    d.every(0.0, 2.0, 0.01,
            [&](double t) { return face(t, t < switch_s ? 11.0 : 0.0, 2.0, "mr_a"); });
    d.process_until(1.5);
    EXPECT_EQ(associations(d.last()), joins ? 1U : 0U) << switch_s;
  }
}

// Higher level: speaker and face streams with the same ID.
TEST(HigherLevel, SpeakerAndFaceWithTheSameId) {
  for (const auto& [name, joins] :
       std::vector<std::pair<std::string, bool>>{{"mr_a", true}, {"mr_b", false}}) {
    Driver d(exact());
    d.every(0.0, 2.0, 0.2, [](double t) { return speaker(t, "mr_a"); });
    d.every(0.0, 2.0, 0.15, [&](double t) { return face(t, 30.0, 2.0, name); });
    d.process_until(1.0);
    EXPECT_EQ(associations(d.last()), joins ? 1U : 0U) << name;
  }
}

// Inter level: "When a single sound stream exists, a speaker stream is associated with it";
// with several, "the sound stream which has the nearest start time".
TEST(InterLevel, SpeakerWithTheOnlySoundStreamElseTheNearestStartTime) {
  {
    Driver d(exact());
    d.every(0.0, 2.0, 0.03, [](double t) { return sound(t, -40.0, 110.0); });
    d.every(1.0, 2.0, 0.2, [](double t) { return speaker(t, "mr_a"); });
    d.process_until(1.5);
    ASSERT_EQ(associations(d.last()), 1U);
  }
  Driver d(exact());
  d.every(0.0, 4.0, 0.03, [](double t) { return sound(t, -40.0, 110.0); });
  d.every(2.0, 4.0, 0.03, [](double t) { return sound(t, 40.0, 200.0); });
  // The speaker starts once both sound streams are confirmed (6 events: 2.15 s).
  d.every(2.4, 4.0, 0.2, [](double t) { return speaker(t, "ms_b"); });
  d.process_until(3.0);
  const auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_NEAR(a[0].azimuth_deg(), 40.0, 1e-6);  // with the sound stream that started at 2.0 s
  EXPECT_NEAR(a[0].f0_hz(), 200.0, 1e-6);
}

// Ours (association_rules.speaker_follows_live_sound): a talker's sound stream goes quiet at
// 1.5 s (dormant from 2.0 s) while their speaker stream goes on, and their voice is heard again
// from 2.5 s as a new sound stream 70° away (in the closed loop: the first one was the folded
// front image of a voice behind the ears' axis). With the rule the association takes the live
// stream in the dormant one's place, keeping its id; without it, it stays at the dormant place
// beside the live stream. A live face in the association keeps the dormant sound where it is,
// and so does voice memory (the new stream's 200 Hz is not the association's 110 Hz voice).
TEST(InterLevel, ALiveSoundStreamTakesTheDormantOnesPlaceBesideALiveSpeaker) {
  struct Case {
    bool rule;
    bool live_face;
    bool voice_memory;
    double expected_azimuth_deg;
  };
  for (const auto& c : std::vector<Case>{{true, false, false, 30.0},
                                         {false, false, false, -40.0},
                                         {true, true, false, -40.0},
                                         {true, false, true, -40.0}}) {
    AssociationSettings settings = exact();
    settings.association.speaker_follows_live_sound = c.rule;
    settings.association.voice_memory = c.voice_memory;
    Driver d(settings);
    d.every(0.0, 1.5, 0.03, [](double t) { return sound(t, -40.0, 110.0); });
    d.every(0.5, 5.0, 0.2, [](double t) { return speaker(t + 0.004, "mr_a"); });
    if (c.live_face)
      d.every(0.0, 5.0, 0.15, [](double t) { return face(t + 0.002, -40.0, 2.0, "mr_a"); });
    d.every(2.5, 5.0, 0.03, [](double t) { return sound(t + 0.001, 30.0, 200.0); });
    d.process_until(1.2);
    auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << c.rule << c.live_face << c.voice_memory;
    const auto id = a[0].id();
    d.process_until(3.5);
    a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << c.rule << c.live_face << c.voice_memory;
    EXPECT_EQ(a[0].id(), id) << c.rule << c.live_face << c.voice_memory;
    EXPECT_NEAR(a[0].azimuth_deg(), c.expected_azimuth_deg, 1e-6)
        << c.rule << c.live_face << c.voice_memory;
    // Its sound member: the live one (200 Hz) with the rule and no live located member.
    EXPECT_NEAR(a[0].f0_hz(), c.expected_azimuth_deg > 0.0 ? 200.0 : 110.0, 1e-6)
        << c.rule << c.live_face << c.voice_memory;
    EXPECT_EQ(d.engine().stats().association.speaker_sound_replaced,
              c.expected_azimuth_deg > 0.0 ? 1U : 0U)
        << c.rule << c.live_face << c.voice_memory;
  }
}

// Ours (association_rules.speaker_follows_sound_near_seen_place): as above, but a stereo camera
// saw the talker at -40 deg with her sound until 1.5 s (both dormant from 2.0 s). A live sound
// stream 70 deg away (at +30) is somebody else's voice under the same speaker stream: with the
// gate the association keeps its seen place; without it, it jumps there. One 25 deg away (at
// -15, inside the 30 deg de-association gate) still takes the dormant sound's place.
TEST(InterLevel, ALiveSoundStreamTakesTheDormantOnesPlaceOnlyNearWhereACameraSawThem) {
  struct Case {
    bool gate;
    double new_sound_deg;
    double expected_azimuth_deg;
  };
  for (const auto& c :
       std::vector<Case>{{true, 30.0, -40.0}, {false, 30.0, 30.0}, {true, -15.0, -15.0}}) {
    AssociationSettings settings = exact();
    settings.association.speaker_follows_sound_near_seen_place = c.gate;
    settings.association.voice_memory = false;  // the new voice is 200 Hz: not refused by F0
    Driver d(settings);
    d.every(0.0, 1.5, 0.03, [](double t) { return sound(t, -40.0, 110.0); });
    d.every(0.0, 1.5, 0.05, [](double t) { return stereo(t + 0.002, -40.0, 2.0); });
    d.every(0.5, 5.0, 0.2, [](double t) { return speaker(t + 0.004, "mr_a"); });
    d.every(2.5, 5.0, 0.03, [&](double t) { return sound(t + 0.001, c.new_sound_deg, 200.0); });
    d.process_until(1.2);
    auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << c.gate << " " << c.new_sound_deg;
    const auto id = a[0].id();
    d.process_until(3.5);
    a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << c.gate << " " << c.new_sound_deg;
    EXPECT_EQ(a[0].id(), id) << c.gate << " " << c.new_sound_deg;
    // Its place: the live sound's when it took the dormant one's place, else the stereo's.
    EXPECT_NEAR(a[0].azimuth_deg(), c.expected_azimuth_deg, 1e-6)
        << c.gate << " " << c.new_sound_deg;
    EXPECT_EQ(d.engine().stats().association.speaker_sound_replaced,
              c.expected_azimuth_deg == c.new_sound_deg ? 1U : 0U)
        << c.gate << " " << c.new_sound_deg;
  }
}

// Contradictions: an association stream holding a sound stream takes no second one; one
// holding no stereo stream takes a stereo stream.
TEST(Contradiction, AssociatedStreamsOnlyWithoutCommonTypes) {
  // Two voices 4° apart: by place (sound_streams_by_place) they would be one source.
  AssociationSettings settings = exact();
  settings.formation.sound_streams_by_place = false;
  Driver d(settings);
  d.every(0.0, 4.0, 0.03, [](double t) { return sound(t, 0.0, 110.0); });
  d.every(0.0, 4.0, 0.15, [](double t) { return face(t, 2.0, 2.0, "mr_a"); });
  d.every(1.5, 4.0, 0.03, [](double t) { return sound(t, 4.0, 200.0); });  // another voice
  d.every(1.5, 4.0, 0.05, [](double t) { return stereo(t, 2.0, 2.0); });
  d.process_until(3.5);
  const auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].member_ids_size(), 3);  // sound 110 Hz, face, stereo; not the 200 Hz sound
  EXPECT_NEAR(a[0].f0_hz(), 110.0, 1e-6);
  EXPECT_GT(d.engine().stats().association.refused_contradictions, 0U);
}

// Voice memory (association_rules.voice_memory): sound 110 Hz, face and stereo form an
// association; the sound stops at 1 s and leaves after 3 s missing; the face and stereo carry on.
// A 200 Hz sound stream at the same place from 4.2 s: with the memory it is refused (another
// voice than the association's); without, it joins.
TEST(Contradiction, VoiceMemoryRefusesASoundOfAnotherF0AfterTheVoiceLeft) {
  for (const bool memory : {true, false}) {
    AssociationSettings settings = exact();
    settings.association.voice_memory = memory;
    Driver d(settings);
    d.every(0.0, 1.0, 0.03, [](double t) { return sound(t, 0.0, 110.0); });
    d.every(0.0, 6.0, 0.15, [](double t) { return face(t + 0.003, 0.0, 2.0, "mr_a"); });
    d.every(0.0, 6.0, 0.05, [](double t) { return stereo(t + 0.002, 0.0, 2.0); });
    d.every(4.2, 6.0, 0.03, [](double t) { return sound(t + 0.001, 1.0, 200.0); });
    d.process_until(5.7);
    const auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << memory;
    bool has_sound = false;
    for (const auto id : a[0].member_ids()) {
      const v1::Stream* m = find(d.last(), id);
      has_sound = has_sound || (m != nullptr && m->kind() == v1::STREAM_SOUND);
    }
    EXPECT_EQ(has_sound, !memory) << memory;
  }
}

// De-association when a member "has not been found for more than 3 sec": the face stops; 2.9 s
// later it is a dormant member, 3.1 s later it has left and the association is dissolved (the
// sound stream, alone, carries on under the association's id).
TEST(Deassociation, MemberMissing29SecondsStaysMissing31Leaves) {
  Driver d(exact());
  d.every(0.0, 8.0, 0.03, [](double t) { return sound(t, 0.0); });
  d.every(0.0, 1.5, 0.15, [](double t) { return face(t, 3.0, 2.0, "mr_a"); });
  const double last_face = 1.35;
  d.process_until(1.4);
  auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  const auto id = a[0].id();
  d.process_until(last_face + 2.9);
  a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  const auto faces = of_kind(d.last(), v1::STREAM_FACE);
  ASSERT_EQ(faces.size(), 1U);
  EXPECT_EQ(faces[0].state(), v1::STREAM_DORMANT);
  d.process_until(last_face + 3.1);
  EXPECT_EQ(associations(d.last()), 0U);
  const auto sounds = of_kind(d.last(), v1::STREAM_SOUND);
  ASSERT_EQ(sounds.size(), 1U);
  EXPECT_EQ(sounds[0].id(), id);
}

// "If the auditory and visual direction difference has been more than 30° for 3 sec, such an
// associated stream is deassociated": the face walks away at 20°/s from 2 s; the difference
// passes 30° after 3.5 s (first tick beyond: 3.6 s). At 2.9 s after that the association holds;
// at 3.1 s it is undone.
TEST(Deassociation, DirectionsApartMoreThan30DegreesFor29SecondsHoldFor31Undo) {
  auto az = [](double t) { return t < 2.0 ? 0.0 : std::min(40.0, 20.0 * (t - 2.0)); };
  Driver d(exact());
  d.every(0.0, 8.0, 0.01, [](double t) { return sound(t, 0.0); });
  d.every(0.0, 8.0, 0.01, [&](double t) { return face(t, az(t), 2.0, "mr_a"); });
  d.process_until(1.9);
  ASSERT_EQ(associations(d.last()), 1U);
  d.process_until(3.6 + 2.9);
  EXPECT_EQ(associations(d.last()), 1U);
  d.process_until(3.6 + 3.1);
  EXPECT_EQ(associations(d.last()), 0U);
  EXPECT_EQ(d.engine().stats().association.members_diverged, 1U);
}

// The association stream's position comes from its most accurate live member: stereo, then
// face, then sound (paper 2 §3.5).
TEST(Position, FromTheMostAccurateLiveMember) {
  Driver d(exact());
  d.every(0.0, 6.0, 0.03, [](double t) { return sound(t, 5.0); });
  d.every(0.0, 4.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
  d.every(0.0, 2.5, 0.05, [](double t) { return stereo(t, 1.0, 2.02); });
  d.process_until(2.0);
  auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  ASSERT_EQ(a[0].member_ids_size(), 3);
  EXPECT_NEAR(a[0].azimuth_deg(), 1.0, 1e-9);  // stereo
  EXPECT_NEAR(a[0].distance_m(), 2.02, 1e-9);
  d.process_until(3.2);  // stereo silent for 0.75 s: dormant
  a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_NEAR(a[0].azimuth_deg(), 0.0, 1e-9);  // face
  d.process_until(4.7);                        // face silent too
  a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_NEAR(a[0].azimuth_deg(), 5.0, 1e-9);  // sound
  EXPECT_TRUE(a[0].has_distance());            // a sound stream gets distance from its partners
}

// Ours: a second sound stream of the same voice beside the first (12° off: outside the ±10°
// gate, inside 1.5 times it) is a split of one talker's events; it ends after two ticks side by
// side (by 1.3 s), the older stays. Another voice (190 Hz: no harmonic relation) there stays a
// stream of its own without sound_streams_by_place; with it, the two are one source by the
// window rule (side by side for more than 50 % of 1 s): by 2.0 s, not by 1.3 s.
TEST(Duplicates, OneVoiceSplitInTwoStreamsBecomesOne) {
  struct Case {
    double f0_hz;
    bool by_place;
    std::size_t at_1_3_s;
    bool merged_by_2_0_s;  // the younger stream ended
  };
  for (const auto& c : std::vector<Case>{{150.0, true, 1, true},
                                         {190.0, true, 2, true},
                                         {150.0, false, 1, true},
                                         {190.0, false, 2, false}}) {
    AssociationSettings settings;
    settings.formation.sound_streams_by_place = c.by_place;
    Driver d(settings);
    d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 0.0, 150.0); });
    d.every(1.0, 3.0, 0.03, [&](double t) { return sound(t + 0.001, 12.0, c.f0_hz); });
    d.process_until(0.9);
    const auto first = of_kind(d.last(), v1::STREAM_SOUND);
    ASSERT_EQ(first.size(), 1U);
    d.process_until(1.3);
    const auto both = of_kind(d.last(), v1::STREAM_SOUND);
    ASSERT_EQ(both.size(), c.at_1_3_s) << c.f0_hz << c.by_place;
    d.process_until(2.0);
    const auto s = of_kind(d.last(), v1::STREAM_SOUND);
    ASSERT_FALSE(s.empty());
    EXPECT_EQ(s[0].id(), first[0].id());
    if (both.size() == 2) {
      bool younger_live = false;
      for (const auto& x : s) younger_live = younger_live || x.id() == both[1].id();
      EXPECT_EQ(!younger_live, c.merged_by_2_0_s) << c.f0_hz << c.by_place;
    }
  }
}

// Ours (sound_streams_by_place): real harmonic grouping splits one voice into groups of unrelated
// F0 in the same frames. A group of a frame within the ±10° gate of a stream that took another
// group of that frame is absorbed: one stream, not two. Off, or 11° away, it is a stream.
TEST(Duplicates, AnotherGroupOfTheSameFrameBesideItsStreamIsAbsorbed) {
  for (const auto& [azimuth_deg, by_place, streams] :
       std::vector<std::tuple<double, bool, std::size_t>>{
           {9.0, true, 1}, {11.0, true, 2}, {9.0, false, 2}}) {
    AssociationSettings settings;
    settings.formation.sound_streams_by_place = by_place;
    Driver d(settings);
    for (int k = 0; k <= 66; ++k) {
      const double t = 0.03 * k;
      d.add(sound(t, 0.0, 202.0));
      if (k >= 17) d.add(sound(t, azimuth_deg, 133.0));  // from 0.51 s, in the same frames
    }
    d.process_until(1.0);
    EXPECT_EQ(of_kind(d.last(), v1::STREAM_SOUND).size(), streams) << azimuth_deg << by_place;
  }
}

// Ids: the association takes over its oldest member's id (the track a subscriber followed);
// that member gets a fresh one.
TEST(Ids, AssociationContinuesTheOldestMembersId) {
  Driver d(exact());
  d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 0.0); });
  d.every(0.5, 3.0, 0.15, [](double t) { return face(t, 1.0, 2.0, "mr_a"); });
  d.process_until(0.4);
  const auto s0 = of_kind(d.last(), v1::STREAM_SOUND);
  ASSERT_EQ(s0.size(), 1U);
  d.process_until(2.5);
  const auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
  ASSERT_EQ(a.size(), 1U);
  EXPECT_EQ(a[0].id(), s0[0].id());
  const auto s1 = of_kind(d.last(), v1::STREAM_SOUND);
  ASSERT_EQ(s1.size(), 1U);
  EXPECT_NE(s1[0].id(), s0[0].id());
  EXPECT_EQ(s1[0].association_id(), a[0].id());
  ASSERT_NE(find(d.last(), a[0].member_ids(0)), nullptr);
}

// Ours (association_rules.live_member_replaces_dormant): a face and a sound stream (110 Hz)
// form an association; the face is occluded at 1.5 s (dormant from 2.0 s) and seen again from
// 2.5 s as a new face stream of the same person 1 m nearer (outside the 40 cm face gate, so a
// stream of its own). Within ±10° of the live sound for more than half of 1 s, it takes the
// dormant face's place by 3.5 s; without the rule the association keeps the dormant face and
// the new face stays a track of its own. Two live faces never share one association: with the
// old face seen again too (from 2.5 s), nothing moves.
TEST(LowerLevel, ALiveStreamTakesADormantMembersPlace) {
  struct Case {
    const char* what;
    bool rule;
    bool old_face_back;
    bool replaced;
  };
  for (const auto& c : std::vector<Case>{{"replaced", true, false, true},
                                         {"rule off", false, false, false},
                                         {"two live faces", true, true, false}}) {
    AssociationSettings settings = exact();
    settings.association.live_member_replaces_dormant = c.rule;
    settings.association.merge_coinciding = false;
    Driver d(settings);
    d.every(0.0, 5.0, 0.03, [](double t) { return sound(t, 0.0, 110.0); });
    d.every(0.0, 1.5, 0.15, [](double t) { return face(t + 0.003, 2.0, 3.0, "mr_a"); });
    if (c.old_face_back)
      d.every(2.5, 5.0, 0.15, [](double t) { return face(t + 0.003, 2.0, 3.0, "mr_a"); });
    d.every(2.5, 5.0, 0.15, [](double t) { return face(t + 0.002, 3.0, 2.0, "mr_a"); });
    d.process_until(1.4);
    auto a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << c.what;
    const auto id = a[0].id();
    // Meanwhile (confirmed at 2.65 s, half of 1 s not yet accumulated) the new face is published
    // as joining the association when it may take the dormant one's place.
    d.process_until(2.9);
    const v1::Stream* new_face = nullptr;
    for (const auto& f : of_kind(d.last(), v1::STREAM_FACE))
      if (std::abs(f.distance_m() - 2.0) < 0.01) new_face = find(d.last(), f.id());
    ASSERT_NE(new_face, nullptr) << c.what;
    EXPECT_EQ(new_face->joining_id(), c.replaced ? id : 0U) << c.what;
    d.process_until(3.5);
    a = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(a.size(), 1U) << c.what;
    EXPECT_EQ(a[0].id(), id) << c.what;
    // The association's face member: the new stream (2 m) when replaced, else the first (3 m).
    const v1::Stream* member_face = nullptr;
    for (const auto mid : a[0].member_ids())
      if (const v1::Stream* m = find(d.last(), mid); m != nullptr && m->kind() == v1::STREAM_FACE)
        member_face = m;
    ASSERT_NE(member_face, nullptr) << c.what;
    EXPECT_NEAR(member_face->distance_m(), c.replaced ? 2.0 : 3.0, 0.01) << c.what;
    EXPECT_EQ(d.engine().stats().association.dormant_replaced > 0, c.replaced) << c.what;
    // Published tracks: the association, plus the new face on its own when not replaced.
    std::size_t lone_faces = 0;
    for (const auto& f : of_kind(d.last(), v1::STREAM_FACE))
      if (f.association_id() == 0) ++lone_faces;
    EXPECT_EQ(lone_faces, c.replaced ? 0U : 1U) << c.what;
  }
}

// Ours (association_rules.merge_coinciding): one person's two association streams. The first
// voice stream (F0 380 Hz, a split of the voice) and the stereo object form one from 0 s; the
// voice stops at 2 s (dormant: it stays a member for 3 s). From 2 s a second voice stream
// (220 Hz) and the face, 1 m further than the stereo range (outside the face-stereo gate), form
// another: its sound may not meet the first's (a common type, paper 2 §3.5). Side by side for
// more than half of 1 s, they become one, the live sound staying. Not when the first voice is
// back at 2.7 s, before that (two live voices: two people side by side), nor when the first is
// all dormant (its stereo object gone too: maybe somebody who left), nor when a face and a
// speaker name two people, nor with the rule off. (live_member_replaces_dormant is off here: it
// would let the second voice take the dormant one's place in the first association directly.)
TEST(Coinciding, OnePersonsTwoAssociationsBecomeOne) {
  struct Case {
    const char* what;
    bool rule;
    bool first_voice_back;
    const char* speaker_name;  // of a speaker stream in the second association ("": none)
    double stereo_until_s;
    std::size_t at_4_5_s;
  };
  for (const auto& c : std::vector<Case>{{"merged", true, false, "", 5.0, 1},
                                         {"rule off", false, false, "", 5.0, 2},
                                         {"two live voices", true, true, "", 5.0, 2},
                                         {"the first all dormant", true, false, "", 2.0, 2},
                                         {"two names", true, false, "mr_b", 5.0, 2}}) {
    AssociationSettings settings = exact();
    settings.association.merge_coinciding = c.rule;
    settings.association.live_member_replaces_dormant = false;
    Driver d(settings);
    d.every(0.0, 2.0, 0.03, [](double t) { return sound(t, 0.0, 380.0); });
    if (c.first_voice_back) d.every(2.7, 5.0, 0.03, [](double t) { return sound(t, 0.0, 380.0); });
    d.every(0.0, c.stereo_until_s, 0.05, [](double t) { return stereo(t + 0.002, 0.0, 2.0); });
    d.every(2.0, 5.0, 0.03, [](double t) { return sound(t + 0.001, 1.0, 220.0); });
    d.every(2.0, 5.0, 0.15, [](double t) { return face(t + 0.003, 1.0, 3.0, "mr_a"); });
    if (*c.speaker_name != 0)
      d.every(2.0, 5.0, 0.2, [&](double t) { return speaker(t + 0.004, c.speaker_name); });
    d.process_until(4.5);
    EXPECT_EQ(associations(d.last()), c.at_4_5_s) << c.what;
    EXPECT_EQ(d.engine().stats().association.coinciding_merged > 0, c.at_4_5_s == 1) << c.what;
    if (c.at_4_5_s != 1) continue;
    // The merged one holds the live voice, the face and the stereo object.
    const auto assoc = of_kind(d.last(), v1::STREAM_ASSOCIATION);
    ASSERT_EQ(assoc.size(), 1U);
    bool live_voice = false, has_face = false, has_stereo = false;
    for (const auto id : assoc[0].member_ids()) {
      const v1::Stream* m = find(d.last(), id);
      if (m == nullptr) continue;
      live_voice = live_voice || (m->kind() == v1::STREAM_SOUND && std::abs(m->f0_hz() - 220) < 20);
      has_face = has_face || m->kind() == v1::STREAM_FACE;
      has_stereo = has_stereo || m->kind() == v1::STREAM_STEREO;
    }
    EXPECT_TRUE(live_voice && has_face && has_stereo) << c.what;
  }
}

}  // namespace
}  // namespace sigtrack::association

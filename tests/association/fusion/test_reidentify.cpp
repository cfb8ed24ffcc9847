// Re-identification (AssociationRules::identity_memory_ms): a new track named by the face (or the
// speaker stream) an ended track carried takes the ended track's id, and before any name a new
// track takes it by place and voice; within the memory only, and never while a live track carries
// that name.
#include <gtest/gtest.h>

#include "../support/driver.hpp"

namespace sigtrack::association {
namespace {

using testing::Driver;
using testing::face;
using testing::of_kind;
using testing::stereo;

AssociationSettings exact() {
  AssociationSettings s;
  s.formation.position_fit_ms = 0.0;
  return s;
}

// The published id of the face stream's track at the last snapshot: its association's, its
// target's if joining, else its own (0: no face stream).
std::uint64_t track_id_of_face(const v1::StreamSnapshot& s) {
  const auto faces = of_kind(s, v1::STREAM_FACE);
  if (faces.empty()) return 0;
  if (faces[0].association_id() != 0) return faces[0].association_id();
  if (faces[0].joining_id() != 0) return faces[0].joining_id();
  return faces[0].id();
}

// Mr. A seen at 0° (face and stereo, associated) for 2 s, then gone (out of sight, silent): his
// association stream lives on with dormant members for 3 s (paper 1: missing 3 s) and ends at
// ~5 s. He comes back at 40° after `gap_s`: 4 s (1 s after his track ended) is within a memory of
// 5 s (his track's id again), 9 s (6 s after) is not (a new id). Somebody else (mr_b) coming back
// is a new track either way.
TEST(Reidentify, AFaceSeenAgainWithinTheMemoryGetsItsTracksId) {
  for (const auto& [gap_s, name, same] : std::vector<std::tuple<double, std::string, bool>>{
           {4.0, "mr_a", true}, {9.0, "mr_a", false}, {4.0, "mr_b", false}}) {
    AssociationSettings s = exact();
    s.association.identity_memory_ms = 5000.0;
    Driver d(s);
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
    d.every(0.0, 2.0, 0.05, [](double t) { return stereo(t, 0.0, 2.0); });
    d.process_until(1.9);
    const std::uint64_t first = track_id_of_face(d.last());
    ASSERT_NE(first, 0U);
    const double back = 2.0 + gap_s;
    d.every(back, back + 2.0, 0.15, [&](double t) { return face(t, 40.0, 2.0, name); });
    d.every(back, back + 2.0, 0.05, [&](double t) { return stereo(t, 40.0, 2.0); });
    d.process_until(back + 1.9);
    const std::uint64_t second = track_id_of_face(d.last());
    ASSERT_NE(second, 0U);
    EXPECT_EQ(second == first, same) << gap_s << " " << name;
  }
}

// While mr_a's first track lives, a second face named mr_a elsewhere does not take its id.
TEST(Reidentify, NotWhileATrackWithTheNameIsLive) {
  Driver d(exact());
  d.every(0.0, 4.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
  d.every(2.0, 4.0, 0.15, [](double t) { return face(t, 60.0, 2.0, "mr_a", 1); });
  d.process_until(3.9);
  const auto faces = of_kind(d.last(), v1::STREAM_FACE);
  ASSERT_EQ(faces.size(), 2U);
  EXPECT_NE(faces[0].id(), faces[1].id());
}

// The published id of the sound stream's track at the last snapshot (0: no sound stream).
std::uint64_t track_id_of_sound(const v1::StreamSnapshot& s) {
  const auto sounds = of_kind(s, v1::STREAM_SOUND);
  if (sounds.empty()) return 0;
  if (sounds[0].association_id() != 0) return sounds[0].association_id();
  if (sounds[0].joining_id() != 0) return sounds[0].joining_id();
  return sounds[0].id();
}

// The first snapshot at or after t_s that publishes a sound stream: its track's id.
std::uint64_t first_sound_track_id(const Driver& d, double t_s) {
  for (const auto& snap : d.snapshots())
    if (static_cast<double>(snap.header().capture_time_ns()) >= t_s * 1e9)
      if (const auto id = track_id_of_sound(snap); id != 0) return id;
  return 0;
}

// Ms. A seen and heard at 0° (face, stereo and her voice at 200 Hz, associated) for 2 s, then
// silent and out of sight: her track ends at ~5 s. At 8 s a voice starts, no face: hers from where
// she was (within the ±10° sound-face gate: 8°) takes her track's id from its first published
// tick; from 12° away, or a voice of another F0 (130 Hz: not 1:1 within 0.06), is somebody new.
TEST(Reidentify, AVoiceBackWhereItWasGetsItsTracksIdAtOnce) {
  for (const auto& [azimuth_deg, f0_hz, same] : std::vector<std::tuple<double, double, bool>>{
           {8.0, 200.0, true}, {-8.0, 205.0, true}, {12.0, 200.0, false}, {0.0, 130.0, false}}) {
    Driver d(exact());
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "ms_a"); });
    d.every(0.0, 2.0, 0.05, [](double t) { return stereo(t, 0.0, 2.0); });
    d.every(0.0, 2.0, 0.03, [](double t) { return testing::sound(t, 0.0, 200.0); });
    d.process_until(1.9);
    const std::uint64_t first = track_id_of_face(d.last());
    ASSERT_NE(first, 0U);
    ASSERT_EQ(track_id_of_sound(d.last()), first);  // one track: the association
    d.every(8.0, 9.0, 0.03, [&](double t) { return testing::sound(t, azimuth_deg, f0_hz); });
    d.process_until(9.0);
    const std::uint64_t back = first_sound_track_id(d, 8.0);
    ASSERT_NE(back, 0U);
    EXPECT_EQ(back == first, same) << azimuth_deg << "° " << f0_hz << " Hz";
  }
}

// identity_by_place_unheard: Ms. A was seen at 0° (face and stereo), never heard, and went out
// of sight; her voice at 8° takes her id from its first tick. Off, or 12° away (beyond the ±10°
// gate), it is a new id (until a name tells).
TEST(Reidentify, AVoiceWhereSomebodyNeverHeardStoodGetsTheirId) {
  for (const auto& [rule, azimuth_deg, same] : std::vector<std::tuple<bool, double, bool>>{
           {true, 8.0, true}, {true, 12.0, false}, {false, 8.0, false}}) {
    AssociationSettings settings = exact();
    settings.association.identity_by_place_unheard = rule;
    Driver d(settings);
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "ms_a"); });
    d.every(0.0, 2.0, 0.05, [](double t) { return stereo(t, 0.0, 2.0); });
    d.process_until(1.9);
    const std::uint64_t first = track_id_of_face(d.last());
    ASSERT_NE(first, 0U);
    d.every(8.0, 9.0, 0.03, [&](double t) { return testing::sound(t, azimuth_deg, 200.0); });
    d.process_until(9.0);
    const std::uint64_t back = first_sound_track_id(d, 8.0);
    ASSERT_NE(back, 0U);
    EXPECT_EQ(back == first, same) << rule << " " << azimuth_deg << "°";
  }
}

// Two ears cannot tell a voice at 30° from one at 150° (its mirror behind them) until the body
// turns. Ms. A was heard and seen at 30°, Ms. B seen at 150°; a voice heard at 30° may be either
// of them: it takes neither id. Without Ms. B there it is Ms. A's.
TEST(Reidentify, NotByPlaceWhenTheMirrorHoldsSomebodyElse) {
  for (const bool b_behind : {true, false}) {
    Driver d(exact());
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 30.0, 2.0, "ms_a"); });
    d.every(0.0, 2.0, 0.03, [](double t) { return testing::sound(t, 30.0, 200.0); });
    if (b_behind) d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 150.0, 2.0, "ms_b", 1); });
    d.process_until(1.9);
    const std::uint64_t a = track_id_of_sound(d.last());
    ASSERT_NE(a, 0U);
    d.every(8.0, 9.0, 0.03, [](double t) { return testing::sound(t, 30.0, 200.0); });
    d.process_until(9.0);
    const std::uint64_t back = first_sound_track_id(d, 8.0);
    ASSERT_NE(back, 0U);
    EXPECT_EQ(back == a, !b_behind);
  }
}

// A body where a known person stood: Mr. A seen (face and stereo) at 0°, 2 m, then out of sight;
// at 8 s a stereo body comes into view where he stood (30 cm off: within the 40 cm stereo gate),
// no face yet: his id from its first tick. 60 cm off (at 0°, 2.6 m) it is somebody new until a
// face tells.
TEST(Reidentify, ABodyWhereAPersonStoodGetsTheirId) {
  for (const auto& [distance_m, same] :
       std::vector<std::pair<double, bool>>{{2.3, true}, {2.6, false}}) {
    Driver d(exact());
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
    d.every(0.0, 2.0, 0.05, [](double t) { return stereo(t, 0.0, 2.0); });
    d.process_until(1.9);
    const std::uint64_t a = track_id_of_face(d.last());
    ASSERT_NE(a, 0U);
    d.every(8.0, 9.0, 0.05, [&](double t) { return stereo(t, 0.0, distance_m); });
    d.process_until(9.0);
    std::uint64_t back = 0;
    for (const auto& snap : d.snapshots())
      if (static_cast<double>(snap.header().capture_time_ns()) >= 8.0e9)
        if (const auto bodies = of_kind(snap, v1::STREAM_STEREO); !bodies.empty()) {
          back = bodies[0].id();
          break;
        }
    ASSERT_NE(back, 0U);
    EXPECT_EQ(back == a, same) << distance_m;
  }
}

// A speaker stream names a track no face names once it has identity_speaker_min_events events:
// Ms. A (face, voice and speaker ID, associated) leaves; her voice comes back 40° away (not by
// place) with speaker ID saying ms_a: after the second speaker event the track has her id. Off
// (identity_from_speaker false) it stays a new one.
TEST(Reidentify, ASpeakerStreamNamesAVoiceWithoutAFace) {
  for (const bool by_speaker : {true, false}) {
    AssociationSettings s = exact();
    s.association.identity_from_speaker = by_speaker;
    Driver d(s);
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "ms_a"); });
    d.every(0.0, 2.0, 0.03, [](double t) { return testing::sound(t, 0.0, 200.0); });
    d.every(0.0, 2.0, 0.2, [](double t) { return testing::speaker(t, "ms_a"); });
    d.process_until(1.9);
    const std::uint64_t a = track_id_of_sound(d.last());
    ASSERT_NE(a, 0U);
    d.every(8.0, 10.0, 0.03, [](double t) { return testing::sound(t, 40.0, 200.0); });
    d.every(8.0, 10.0, 0.2, [](double t) { return testing::speaker(t, "ms_a"); });
    d.process_until(10.0);
    EXPECT_EQ(track_id_of_sound(d.last()) == a, by_speaker);
  }
}

}  // namespace
}  // namespace sigtrack::association

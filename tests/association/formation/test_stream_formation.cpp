// Stream formation rules (paper 1 §4.3, paper 2 §3.5), one test per rule at its edge.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/builders.hpp"
#include "sigtrack/association/stream_formation.hpp"

namespace sigtrack::association {
namespace {

using testing::face;
using testing::s_to_ns;
using testing::sound;
using testing::speaker;
using testing::stereo;

constexpr double kPi = 3.14159265358979323846;

// World = body (yaw 0).
Observation w(Observation o) {
  o.azimuth_deg = o.body_azimuth_deg;
  return o;
}

struct Fixture {
  FormationSettings settings;
  DeassociationRules deassociation;
  StreamFormation formation{settings, deassociation};
  void connect(Observation o) { formation.connect({w(std::move(o))}); }
  std::size_t live() const {
    std::size_t n = 0;
    for (const auto& s : formation.streams()) n += s->ended() ? 0 : 1;
    return n;
  }
  const Stream& stream(std::size_t i) const { return *formation.streams().at(i); }
};

// Paper 2 §3.5: "direction difference is within ±10°". A steady stream at 0°: 9° joins, 11° not.
TEST(SoundFormation, JoinsWithin10DegreesNot11) {
  for (const double az : {9.0, -9.0}) {
    Fixture f;
    for (int k = 0; k < 5; ++k) f.connect(sound(0.03 * k, 0.0));
    f.connect(sound(0.15, az));
    EXPECT_EQ(f.formation.streams().size(), 1U) << az;
    EXPECT_EQ(f.stream(0).events(), 6U);
  }
  for (const double az : {11.0, -11.0}) {
    Fixture f;
    for (int k = 0; k < 5; ++k) f.connect(sound(0.03 * k, 0.0));
    f.connect(sound(0.15, az));
    EXPECT_EQ(f.formation.streams().size(), 2U) << az;
  }
}

// "they have harmonic relationship": 2:1 joins; 1.05 joins, 1.07 not (tolerance 0.06).
TEST(SoundFormation, NeedsACommonF0ByHarmonicRelation) {
  const std::vector<std::pair<double, bool>> cases{{150.0 * 1.05, true},
                                                   {150.0 * 1.07, false},
                                                   {300.0, true},
                                                   {75.0, true},
                                                   {150.0 * 2.2, false}};
  for (const auto& [f0, joins] : cases) {
    Fixture f;
    for (int k = 0; k < 5; ++k) f.connect(sound(0.03 * k, 0.0, 150.0));
    f.connect(sound(0.15, 1.0, f0));
    EXPECT_EQ(f.formation.streams().size(), joins ? 1U : 2U) << f0;
  }
}

TEST(SoundFormation, HarmonicMismatchRanksOctavesBehindUnison) {
  EXPECT_NEAR(harmonic_mismatch(150, 153, 4, 0.06), 0.02, 1e-12);
  EXPECT_NEAR(harmonic_mismatch(150, 300, 4, 0.06), 0.06, 1e-12);  // exact octave: (2-1)·0.06
  EXPECT_LT(harmonic_mismatch(150, 170, 4, 0.06), 0.0);
  EXPECT_LT(harmonic_mismatch(100, 500, 4, 0.06), 0.0);  // 5:1 beyond max_n
  EXPECT_LT(harmonic_mismatch(0, 150, 4, 0.06), 0.0);
}

// Paper 2 §3.5: "the same face ID and their distance is within 40 cm". Across the line of sight
// at 2 m: 39 cm joins, 41 cm starts a stream.
TEST(FaceFormation, SameIdWithin40CentimetresNot41) {
  for (const auto& [across_m, joins] :
       std::vector<std::pair<double, bool>>{{0.39, true}, {0.41, false}}) {
    Fixture f;
    f.connect(face(0.0, 0.0, 2.0, "mr_a"));
    f.connect(face(0.15, 0.0, 2.0, "mr_a"));
    const double az = across_m / 2.0 * 180.0 / kPi;  // mean distance × angle = across
    f.connect(face(0.30, az, 2.0, "mr_a"));
    EXPECT_EQ(f.formation.streams().size(), joins ? 1U : 2U) << across_m;
  }
}

TEST(FaceFormation, AnotherIdStartsAStreamARunnerUpIdJoins) {
  Fixture f;
  f.connect(face(0.0, 0.0, 2.0, "mr_a"));
  Observation other = face(0.15, 0.0, 2.0, "mr_b");
  other.labels = {{"mr_b", 0.9}, {"guest", 0.05}, {"mr_a", 0.01}};  // mr_a third: beyond rank 2
  f.connect(other);
  EXPECT_EQ(f.formation.streams().size(), 2U);
  Observation runner_up = face(0.30, 0.0, 2.0, "guest");
  runner_up.labels = {{"guest", 0.6}, {"mr_a", 0.3}};  // an identification error
  f.connect(runner_up);
  EXPECT_EQ(f.formation.streams().size(), 2U);
  EXPECT_EQ(f.stream(0).events(), 2U);
}

// Ours (face_unknown_matches_any): an unrecognised face names nobody, so it is no other
// person's. Frames of one face alternately named mr_a and unknown, and a stream of unknown faces
// that is named later, make one stream each at their place (within the 40 cm gate); without the
// rule, every unknown run starts a second stream. An unknown face 41 cm away is another stream
// either way, and a named face still prefers the stream of its own name.
TEST(FaceFormation, AnUnknownFaceJoinsTheStreamAtItsPlace) {
  const auto unknown = [](double t, double az, double d) {
    Observation o = face(t, az, d, "unknown");
    o.labels = {{"unknown", 1.0}};
    return o;
  };
  for (const bool rule : {true, false}) {
    FormationSettings settings;
    settings.face_unknown_matches_any = rule;
    Fixture f{settings, {}};  // the formation copies its settings
    f.connect(face(0.0, 0.0, 2.0, "mr_a"));
    f.connect(unknown(0.15, 0.5, 2.0));
    f.connect(face(0.30, 0.0, 2.0, "mr_a"));
    f.connect(unknown(0.45, 0.5, 2.0));
    EXPECT_EQ(f.formation.streams().size(), rule ? 1U : 2U) << rule;
    EXPECT_EQ(f.stream(0).events(), rule ? 4U : 2U) << rule;
    // A stream of unknown faces (at 40° here) takes a named face at its place.
    f.connect(unknown(0.0, 40.0, 2.0));
    const std::size_t before = f.formation.streams().size();
    f.connect(face(0.15, 40.0, 2.0, "ms_b"));
    EXPECT_EQ(f.formation.streams().size(), rule ? before : before + 1) << rule;
  }
  FormationSettings settings;
  settings.face_unknown_matches_any = true;
  Fixture f{settings, {}};
  f.connect(face(0.0, 0.0, 2.0, "mr_a"));
  const double az = 0.41 / 2.0 * 180.0 / kPi;
  f.connect(unknown(0.15, az, 2.0));
  EXPECT_EQ(f.formation.streams().size(), 2U);
  // Named mr_a, beside both: the stream of its name (rank 0) wins over the unknown one.
  f.connect(face(0.30, az / 2.0, 2.0, "mr_a"));
  EXPECT_EQ(f.stream(0).events(), 2U);
  EXPECT_EQ(f.stream(1).events(), 1U);
}

// Face IDs are checked over the whole stream (paper 2 §3.5): a stream started with a wrong ID
// takes the right one after the later events vote.
TEST(FaceFormation, IdIsReVotedOverTheStream) {
  Fixture f;
  Observation first = face(0.0, 0.0, 2.0, "guest");
  first.labels = {{"guest", 0.6}, {"mr_a", 0.3}};
  f.connect(first);
  ASSERT_EQ(f.stream(0).label(), "guest");
  for (int k = 1; k <= 4; ++k) {
    Observation o = face(0.15 * k, 0.0, 2.0, "mr_a");
    o.labels = {{"mr_a", 0.9}, {"guest", 0.05}};
    f.connect(o);
  }
  ASSERT_EQ(f.formation.streams().size(), 1U);
  EXPECT_EQ(f.stream(0).label(), "mr_a");
  EXPECT_EQ(f.stream(0).labels().front().name, "mr_a");
  EXPECT_GT(f.stream(0).labels().front().probability, 0.5);
}

TEST(StereoFormation, Within40CentimetresNot41) {
  for (const auto& [d, joins] : std::vector<std::pair<double, bool>>{{2.39, true}, {2.41, false}}) {
    Fixture f;
    f.connect(stereo(0.0, 10.0, 2.0));
    f.connect(stereo(0.05, 10.0, d));
    EXPECT_EQ(f.formation.streams().size(), joins ? 1U : 2U) << d;
  }
}

// One detection per stream and frame: two objects of one frame near a stream, the nearer joins.
TEST(StereoFormation, OneStreamTakesOneObjectPerFrame) {
  Fixture f;
  f.connect(stereo(0.0, 0.0, 2.0));
  f.formation.connect({w(stereo(0.05, 0.0, 2.3, 0)), w(stereo(0.05, 0.0, 2.05, 1))});
  ASSERT_EQ(f.formation.streams().size(), 2U);
  EXPECT_EQ(f.stream(0).events(), 2U);
  EXPECT_NEAR(f.stream(1).position_at(s_to_ns(0.05)).distance_m, 2.3, 1e-9);
}

// "a speaker event is always connected to a speaker stream if any"; the stream's name is re-voted
// ("the wrong ID can be corrected with progress of time").
TEST(SpeakerFormation, AlwaysToTheSpeakerStreamAndItsNameIsReVoted) {
  Fixture f;
  f.connect(speaker(0.0, "mr_b"));
  for (int k = 1; k <= 5; ++k) f.connect(speaker(0.2 * k, "mr_a"));
  ASSERT_EQ(f.formation.streams().size(), 1U);
  EXPECT_EQ(f.stream(0).events(), 6U);
  EXPECT_EQ(f.stream(0).label(), "mr_a");
}

// Ours: an established speaker stream keeps to its speaker; another speaker's turn starts a new
// speaker stream instead of relabelling this one (and its association stream).
TEST(SpeakerFormation, AnotherSpeakersTurnStartsANewStream) {
  Fixture f;
  for (int k = 0; k < 5; ++k) f.connect(speaker(0.2 * k, "mr_a"));
  Observation b = speaker(1.0, "mr_b");
  b.labels = {{"mr_b", 0.8}, {"guest", 0.1}, {"mr_a", 0.05}};  // mr_a third: not this speaker
  f.connect(b);
  ASSERT_EQ(f.formation.streams().size(), 2U);
  EXPECT_EQ(f.stream(0).label(), "mr_a");
  EXPECT_EQ(f.stream(1).label(), "mr_b");
  Observation err = speaker(1.2, "guest");
  err.labels = {{"guest", 0.5}, {"mr_a", 0.4}};  // an identification error: mr_a runner-up
  f.connect(err);
  EXPECT_EQ(f.stream(0).events(), 6U);
}

// Ours: a speaker stream whose first names were identification errors is not sure of its speaker
// while the vote is close. Four events (guest4, guest4, ms_h, guest4: guest4 best, ms_h runner-up
// with more than half its votes; established) and then ms_h, without guest4 among its best two,
// is still its event: one voice, one stream. Sure of its name (the third event guest4 too: votes
// 4:1), the stream leaves ms_h's turn to a new stream.
TEST(SpeakerFormation, AStreamNotSureOfItsSpeakerTakesItsRunnerUp) {
  for (const bool contested : {true, false}) {
    Fixture f;
    const auto event = [](double t, const char* best, double p, const char* second) {
      Observation o = speaker(t, best);
      o.labels = {{best, p}, {second, 0.3}, {"guest9", 0.05}};
      return o;
    };
    f.connect(event(0.0, "guest4", 0.6, "ms_h"));
    f.connect(event(0.2, "guest4", 0.6, "ms_h"));
    f.connect(contested ? event(0.4, "ms_h", 0.5, "guest2") : event(0.4, "guest4", 0.6, "ms_e"));
    f.connect(event(0.6, "guest4", 0.4, "ms_e"));
    ASSERT_EQ(f.formation.streams().size(), 1U);
    ASSERT_EQ(f.stream(0).label(), "guest4");
    f.connect(event(0.8, "ms_h", 0.5, "guest2"));
    EXPECT_EQ(f.formation.streams().size(), contested ? 1U : 2U) << contested;
  }
}

// "A stream is terminated if there is no event to be connected for more than 500 ms."
TEST(Keepalive, StreamLivesAt490MsWithoutEventsEndsAt510) {
  for (const auto& [gap_s, ends] :
       std::vector<std::pair<double, bool>>{{0.49, false}, {0.51, true}}) {
    Fixture f;
    for (int k = 0; k < 5; ++k) f.connect(sound(0.03 * k, 0.0));
    const double last = 0.12;
    std::vector<std::uint64_t> ended;
    f.formation.expire(s_to_ns(last + gap_s), ended);
    EXPECT_EQ(ended.size(), ends ? 1U : 0U) << gap_s;
    // An event after the gap joins only a stream that still lives.
    Fixture g;
    for (int k = 0; k < 5; ++k) g.connect(sound(0.03 * k, 0.0));
    g.connect(sound(last + gap_s, 0.0));
    EXPECT_EQ(g.formation.streams().size(), ends ? 2U : 1U) << gap_s;
  }
}

// Paper 1 §4.3: a member of an association stream keeps its place as a dormant member for 3 s.
// speaker_wakes_on_best_name: a dormant speaker stream (an association member, 1 s without
// events) takes back an event naming its speaker best, not one naming it second; a live stream
// takes the runner-up as before (AnotherSpeakersTurnStartsANewStream).
TEST(SpeakerFormation, ADormantStreamWakesOnlyOnItsBestName) {
  for (const bool rule : {true, false}) {
    for (const bool best : {true, false}) {
      Fixture f;
      f.settings.speaker_wakes_on_best_name = rule;
      f.formation = StreamFormation{f.settings, f.deassociation};
      for (int k = 0; k < 5; ++k) f.connect(speaker(0.2 * k, "mr_f"));
      f.formation.find(f.stream(0).key())->set_association(1);
      Observation e = speaker(1.8, "ms_h");  // 1 s after its last event: dormant
      e.labels = best ? std::vector<Label>{{"mr_f", 0.9}, {"ms_h", 0.4}}
                      : std::vector<Label>{{"ms_h", 0.9}, {"mr_f", 0.4}};
      f.connect(e);
      const bool wakes = best || !rule;
      EXPECT_EQ(f.stream(0).events(), wakes ? 6U : 5U) << rule << best;
      EXPECT_EQ(f.formation.streams().size(), wakes ? 1U : 2U) << rule << best;
    }
  }
}

TEST(Keepalive, AssociationMemberStaysDormantUntil3Seconds) {
  for (const auto& [gap_s, ends] :
       std::vector<std::pair<double, bool>>{{2.9, false}, {3.1, true}}) {
    Fixture f;
    for (int k = 0; k < 5; ++k) f.connect(sound(0.03 * k, 0.0));
    f.formation.find(f.stream(0).key())->set_association(1);
    std::vector<std::uint64_t> ended;
    f.formation.expire(s_to_ns(0.12 + gap_s), ended);
    EXPECT_EQ(ended.size(), ends ? 1U : 0U) << gap_s;
  }
}

// "If there are multiple candidates, the most reliable one is selected": an event within the
// gate of an established stream and of a stream born a moment ago joins the established one,
// even where it is a little nearer the young one.
TEST(SoundFormation, MostReliableCandidateWins) {
  Fixture f;
  for (int k = 0; k < 40; ++k) f.connect(sound(0.03 * k, 0.0));  // 1.2 s at 0°
  f.connect(sound(1.20, 12.0));  // outside the gate: a young stream at 12°
  for (int k = 1; k <= 6; ++k) f.connect(sound(1.20 + 0.005 * k, 12.0));
  ASSERT_EQ(f.formation.streams().size(), 2U);
  ASSERT_TRUE(f.stream(1).confirmed());
  f.connect(sound(1.25, 6.5));  // 6.5° from the old, 5.5° from the young
  EXPECT_EQ(f.stream(0).events(), 41U);
}

// One voice's first events, ±5° about it, start two tentative streams 13° apart (the second
// event is outside the first's ±10°); each takes the events nearer it. The one confirmed first
// takes the other's events (absorb_tentative_duplicates): one stream, at the mean of them all.
struct SplitVoice {
  double far_f0_hz = 150.0;    // F0 of the events of the stream confirmed first
  double near_az_deg = -45.0;  // where the other stream's events are
  void feed(Fixture& f) const {
    f.connect(sound(0.00, near_az_deg));  // the other stream starts
    f.connect(sound(0.03, -58.0, far_f0_hz));
    f.connect(sound(0.06, -60.0, far_f0_hz));
    f.connect(sound(0.09, near_az_deg - 1.0));
    f.connect(sound(0.12, -59.0, far_f0_hz));
    f.connect(sound(0.15, -57.0, far_f0_hz));
    f.connect(sound(0.18, -60.0, far_f0_hz));
    f.connect(sound(0.21, -58.0, far_f0_hz));  // its sixth event: confirmed
  }
};

TEST(SoundFormation, AConfirmedStreamTakesTheTentativeStreamOfItsVoiceBesideIt) {
  Fixture f;
  SplitVoice{}.feed(f);
  ASSERT_EQ(f.live(), 1U);
  const Stream* s = nullptr;
  for (const auto& p : f.formation.streams())
    if (!p->ended()) s = p.get();
  EXPECT_TRUE(s->confirmed());
  EXPECT_EQ(s->events(), 8U);
  EXPECT_EQ(s->start_ns(), 0);  // the first event's time
  EXPECT_EQ(f.formation.stats().tentative_absorbed, 1U);
  // The 0.21 s span is shorter than min_slope_span_ms: the mean of the eight events.
  const double mean = (-45 - 46 - 58 - 60 - 59 - 57 - 60 - 58) / 8.0;
  EXPECT_NEAR(s->position_at(s_to_ns(0.21)).azimuth_deg, mean, 1e-9);
  // Off: two streams, the confirmed one at the mean of its six (2.5° further off).
  Fixture off;
  off.settings.absorb_tentative_duplicates = false;
  off.formation = StreamFormation{off.settings, off.deassociation};
  SplitVoice{}.feed(off);
  EXPECT_EQ(off.live(), 2U);
  EXPECT_EQ(off.formation.stats().tentative_absorbed, 0U);
}

TEST(SoundFormation, NoTentativeStreamOfAnotherVoiceOrBeyondTheDuplicateGateIsTaken) {
  // Another voice: F0 150 against 165 (10 %, beyond the 0.06 tolerance).
  Fixture other_voice;
  SplitVoice{165.0}.feed(other_voice);
  EXPECT_EQ(other_voice.live(), 2U);
  // The same voice 16.7° away, beyond the 1.5 x 10° duplicate gate (-41.5 against -58.7).
  Fixture far;
  SplitVoice{150.0, -41.0}.feed(far);
  EXPECT_EQ(far.live(), 2U);
  EXPECT_EQ(far.formation.stats().tentative_absorbed, 0U);
}

TEST(Confirmation, StreamsNeedTheirTypesEventCount) {
  Fixture f;
  for (int k = 0; k < f.settings.sound_confirm_events - 1; ++k) f.connect(sound(0.03 * k, 0.0));
  EXPECT_FALSE(f.stream(0).confirmed());
  f.connect(sound(0.5, 0.0));
  EXPECT_TRUE(f.stream(0).confirmed());
}

// Sound heard while the motor ran (sound_motor_noise: join): it continues a confirmed stream it
// matches, and starts none — neither alone nor beside a tentative stream it would confirm.
TEST(SoundFormation, HeardWhileTurningItOnlyContinuesAConfirmedStream) {
  const auto turning = [](double t_s, double az) {
    Observation o = sound(t_s, az);
    o.joins_only = true;
    return o;
  };
  Fixture f;
  for (int k = 0; k < f.settings.sound_confirm_events; ++k) f.connect(sound(0.03 * k, 0.0));
  ASSERT_TRUE(f.stream(0).confirmed());
  const auto before = f.stream(0).events();
  f.connect(turning(0.20, 3.0));  // beside the person's stream: taken
  EXPECT_EQ(f.stream(0).events(), before + 1);
  f.connect(turning(0.23, 40.0));  // nothing there: no stream starts
  EXPECT_EQ(f.formation.streams().size(), 1U);
  EXPECT_EQ(f.formation.stats().not_joined, 1U);
  f.connect(sound(0.26, -40.0));  // at rest: a new (tentative) stream
  ASSERT_EQ(f.formation.streams().size(), 2U);
  ASSERT_FALSE(f.stream(1).confirmed());
  for (int k = 0; k < 8; ++k) f.connect(turning(0.29 + 0.03 * k, -40.0));
  EXPECT_EQ(f.stream(1).events(), 1U);  // the tentative stream took none of them
  EXPECT_FALSE(f.stream(1).confirmed());
  EXPECT_EQ(f.formation.stats().not_joined, 9U);
}

// Synchronisation: a stream without an event in a slot is interpolated on its regression line.
TEST(StreamPosition, FollowsTheRegressionLineAndHoldsAfterTheBound) {
  FormationSettings s;
  s.sound_slope_prior = false;  // the least-squares line (the prior: the next test)
  Stream st(1, 1, w(sound(0.0, 0.0)), s);
  for (int k = 1; k <= 15; ++k) st.add(w(sound(0.03 * k, 10.0 * 0.03 * k)));  // 10 deg/s
  EXPECT_NEAR(st.position_at(s_to_ns(0.45)).azimuth_deg, 4.5, 1e-6);
  EXPECT_NEAR(st.position_at(s_to_ns(0.50)).azimuth_deg, 5.0, 1e-6);  // 50 ms past the last
  // Followed for max_extrapolation_ms (100 ms) past the last event, then held.
  EXPECT_NEAR(st.position_at(s_to_ns(2.0)).azimuth_deg, 5.5, 1e-6);
}

// sound_slope_prior: the slope of a sound stream's line is Sxy / (Sxx + (5 / 20)^2) (the sound's
// sd and the walker's speed sd). Events at 0, 0.1, 0.2, 0.3 s at 0, 0, 0, 6°: mean 1.5° at 0.15 s,
// Sxx 0.05 s², Sxy 0.9 °s. Least squares: 18°/s, 4.2° at the last event; the prior: 0.9 / 0.1125
// = 8°/s, 2.7°. A face stream's line is least squares either way.
TEST(StreamPosition, ASoundLinesSlopeHasTheWalkersSpeedPrior) {
  const double az[] = {0.0, 0.0, 0.0, 6.0};
  for (const bool prior : {true, false}) {
    FormationSettings s;
    s.sound_slope_prior = prior;
    Stream st(1, 1, w(sound(0.0, az[0])), s);
    for (int k = 1; k < 4; ++k) st.add(w(sound(0.1 * k, az[k])));
    EXPECT_NEAR(st.position_at(s_to_ns(0.3)).azimuth_deg, prior ? 2.7 : 4.2, 1e-9) << prior;
    Stream fa(2, 2, w(face(0.0, az[0], 1.5, "a")), s);
    for (int k = 1; k < 4; ++k) fa.add(w(face(0.1 * k, az[k], 1.5, "a")));
    EXPECT_NEAR(fa.position_at(s_to_ns(0.3)).azimuth_deg, 4.2, 1e-9) << prior;
  }
}

}  // namespace
}  // namespace sigtrack::association

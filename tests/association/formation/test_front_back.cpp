// Front-back ambiguity of two ears (FormationSettings::resolve_front_back): while the body turns,
// a sound stream moves to the side whose world track a person explains. The events are built from
// a source's true world azimuth φ and the body yaw ψ: the ears report θ = φ − ψ folded into ±90°
// (a source behind at body azimuth 120° is heard at 60°), plus a deterministic ±3° jitter (inside
// the papers' ±10° for sound).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/builders.hpp"
#include "sigtrack/association/stream_formation.hpp"

namespace sigtrack::association {
namespace {

using testing::sound;

// What the two ears measure: the body azimuth folded into the front half.
double heard_body_azimuth_deg(double world_deg, double yaw_deg) {
  const double body = wrap_azimuth_deg(world_deg - yaw_deg);
  if (body > 90.0) return 180.0 - body;
  if (body < -90.0) return -180.0 - body;
  return body;
}

Observation heard(double t_s, double world_deg, double yaw_deg, int k) {
  Observation o = sound(t_s, heard_body_azimuth_deg(world_deg, yaw_deg) + (k % 2 ? 3.0 : -3.0));
  o.body_yaw_deg = yaw_deg;
  o.azimuth_deg = wrap_azimuth_deg(yaw_deg + o.body_azimuth_deg);  // the intake's front reading
  return o;
}

struct TurningScene {
  FormationSettings settings;
  DeassociationRules deassociation;
  StreamFormation formation{settings, deassociation};
  // Events every 30 ms for `duration_s`; world(t) and yaw(t) give the scene.
  template <class World, class Yaw>
  void play(double duration_s, World world, Yaw yaw, const Stream** out = nullptr) {
    for (int k = 0; 0.03 * k <= duration_s + 1e-9; ++k) {
      const double t = 0.03 * k;
      formation.connect({heard(t, world(t), yaw(t), k)});
    }
    if (out) *out = formation.streams().front().get();
  }
  std::size_t streams() const { return formation.streams().size(); }
  const Stream& first() const { return *formation.streams().front(); }
};

// 1 s still, then a turn of 40° at 40°/s, then 1 s still.
double turn_40(double t) { return t < 1.0 ? 0.0 : (t < 2.0 ? 40.0 * (t - 1.0) : 40.0); }

// A still talker behind at 150° (body 150° -> 110°, heard at 30° -> 70°): the front track runs at
// twice the turn's speed, the one behind stands still; the stream moves behind and ends at 150°
// (±5°: the ±3° jitter and the line fit's lag), as one stream.
TEST(FrontBack, AStillTalkerBehindIsFoundWhileTurning) {
  TurningScene r;
  r.play(
      3.0, [](double) { return 150.0; }, turn_40);
  EXPECT_EQ(r.streams(), 1U);
  EXPECT_TRUE(r.first().behind());
  EXPECT_NEAR(r.first().position_at(testing::s_to_ns(3.0)).azimuth_deg, 150.0, 5.0);
  EXPECT_TRUE(r.first().side_resolved());
}

// Whether the side is known (published as Stream.front_back_unresolved, which sig-attention's
// active audition answers with a small turn): not before the turn, whichever side the talker is
// on; after it, yes, in front as behind.
TEST(FrontBack, TheSideIsResolvedOnlyByTheTurn) {
  for (const double world : {150.0, 30.0}) {
    TurningScene r;
    for (int k = 0; 0.03 * k <= 3.0 + 1e-9; ++k) {
      const double t = 0.03 * k;
      r.formation.connect({heard(t, world, turn_40(t), k)});
      // turn_40 starts at 1.0 s; 10° of it (front_back_min_yaw_span_deg) take 0.25 s.
      if (t < 1.2) {
        EXPECT_FALSE(r.first().side_resolved()) << world << " at " << t << " s";
      }
    }
    EXPECT_TRUE(r.first().side_resolved()) << world;
    EXPECT_EQ(r.first().behind(), world > 90.0);
  }
}

// The same turn with the talker in front at 30°: it stays in front, at 30°.
TEST(FrontBack, AStillTalkerInFrontStaysInFront) {
  TurningScene r;
  r.play(
      3.0, [](double) { return 30.0; }, turn_40);
  EXPECT_EQ(r.streams(), 1U);
  EXPECT_FALSE(r.first().behind());
  EXPECT_NEAR(r.first().position_at(testing::s_to_ns(3.0)).azimuth_deg, 30.0, 5.0);
}

// A talker behind at 120° that the turn (0° -> 60°) brings round to the front (body 120° -> 60°):
// found behind while turning, it crosses the side line and ends in front, at 120°.
TEST(FrontBack, ATalkerTurnedToTheFrontEndsInFrontAtItsDirection) {
  TurningScene r;
  r.play(
      3.5, [](double) { return 120.0; },
      [](double t) { return t < 1.0 ? 0.0 : (t < 2.5 ? 40.0 * (t - 1.0) : 60.0); });
  EXPECT_EQ(r.streams(), 1U);
  EXPECT_FALSE(r.first().behind());
  EXPECT_NEAR(r.first().position_at(testing::s_to_ns(3.5)).azimuth_deg, 120.0, 5.0);
}

// A still talker behind near the side line (100°, heard at 80°) and a turn of 40°/s that starts
// at 1.5 s and brings it to the front at 1.75 s: the stream, in front at 80° at first (no turn, no
// telling), is on the talker's track at 100° (±5°: the jitter and the line's lag) by 2.0 s, 12°
// after the crossing, and stays there.
TEST(FrontBack, ATalkerCarriedToTheFrontAcrossTheSideLineIsFoundThere) {
  TurningScene r;
  for (int k = 0; 0.03 * k <= 3.0 + 1e-9; ++k) {
    const double t = 0.03 * k;
    r.formation.connect({heard(t, 100.0, t < 1.5 ? 0.0 : std::min(60.0, 40.0 * (t - 1.5)), k)});
    if (t < 1.5 - 1e-9) {
      EXPECT_NEAR(r.first().position_at(testing::s_to_ns(t)).azimuth_deg, 80.0, 5.0) << t;
    } else if (t > 2.0) {
      EXPECT_NEAR(r.first().position_at(testing::s_to_ns(t)).azimuth_deg, 100.0, 5.0) << t;
    }
  }
  EXPECT_EQ(r.streams(), 1U);
  EXPECT_FALSE(r.first().behind());
}

// A still talker in front at 70° that a slow turn (0° -> -45° at 9°/s, paper 1 Fig. 5's) carries
// behind (body 70° -> 115°): its events change sides at the side line, its track does not; the
// stream stays at 70° (±5°) the whole time and ends behind. (Its mirror runs straight at 18°/s
// while the turn lasts, which a walker explains too: it must not be taken at the crossing.)
TEST(FrontBack, AStillTalkerCarriedBehindAcrossTheSideLineKeepsItsDirection) {
  TurningScene r;
  const auto yaw = [](double t) { return t < 1.0 ? 0.0 : std::max(-45.0, -9.0 * (t - 1.0)); };
  for (int k = 0; 0.03 * k <= 7.0 + 1e-9; ++k) {
    const double t = 0.03 * k;
    r.formation.connect({heard(t, 70.0, yaw(t), k)});
    if (t > 0.3) {
      EXPECT_NEAR(r.first().position_at(testing::s_to_ns(t)).azimuth_deg, 70.0, 5.0) << t;
    }
  }
  EXPECT_EQ(r.streams(), 1U);
  EXPECT_TRUE(r.first().behind());
}

// Without a turn the two sides cannot be told apart: the stream stays in front (the default).
TEST(FrontBack, WithoutATurnTheStreamStaysInFront) {
  TurningScene r;
  r.play(
      3.0, [](double) { return 150.0; }, [](double) { return 0.0; });
  EXPECT_FALSE(r.first().behind());
  EXPECT_NEAR(r.first().position_at(testing::s_to_ns(3.0)).azimuth_deg, 30.0, 5.0);
  EXPECT_FALSE(r.first().side_resolved());
}

// A walker in front, followed by the body (paper 2's Mr. A walking in: 100° to 30° at 20°/s while
// the body turns back at 7°/s) — its mirror moves slower than it does, yet it stays in front: a
// walker explains its straight track as well, and the decision needs a clear margin.
TEST(FrontBack, AWalkerFollowedByTheBodyStaysInFront) {
  TurningScene r;
  r.play(
      3.0, [](double t) { return 90.0 - 20.0 * t; }, [](double t) { return 50.0 - 7.0 * t; });
  EXPECT_FALSE(r.first().behind());
  EXPECT_NEAR(r.first().position_at(testing::s_to_ns(3.0)).azimuth_deg, 30.0, 5.0);
}

// A sound stream a camera confirms (associated with a face or stereo stream) stays in front.
TEST(FrontBack, AStreamSeenInFrontIsNotMovedBehind) {
  TurningScene r;
  for (int k = 0; k < 5; ++k) r.formation.connect({heard(0.03 * k, 150.0, 0.0, k)});
  EXPECT_FALSE(r.first().side_resolved());
  r.formation.streams().front()->set_seen_in_front(true);
  EXPECT_TRUE(r.first().side_resolved());  // a camera sees it: in front
  r.play(
      3.0, [](double) { return 150.0; }, turn_40);
  EXPECT_FALSE(r.first().behind());
}

// A silent talker's stream kept as a dormant association member (paper 1: up to 3 s) is matched
// by where it was, not by its mirror. Mr. A talks at 20° with the body at 20° (his mirror: 200°);
// then the body turns to Ms. B at 55° (20° -> 55° at 35°/s) while she talks with the same F0.
// Her mirror, 2ψ + 125°, meets his at ψ = 37.5°: his stream, older and so more reliable than
// hers, took her events there and followed her to 55° (seen in the four-in-turn replay).
TEST(FrontBack, ADormantStreamDoesNotTakeAnotherTalkerByItsMirror) {
  TurningScene r;
  for (int k = 0; 0.03 * k <= 1.0 + 1e-9; ++k)
    r.formation.connect({heard(0.03 * k, 20.0, 20.0, k)});
  Stream& a = *r.formation.streams().front();
  a.set_association(99);  // dormant member: accepts events for deassociation.missing_ms
  const auto a_events = a.events();
  const auto yaw = [](double t) { return std::min(55.0, 20.0 + 35.0 * std::max(0.0, t - 1.5)); };
  for (int k = 0; 1.2 + 0.03 * k <= 3.0 + 1e-9; ++k) {
    const double t = 1.2 + 0.03 * k;
    r.formation.connect({heard(t, 55.0, yaw(t), k)});
  }
  EXPECT_EQ(a.events(), a_events);
  EXPECT_NEAR(a.position_at(testing::s_to_ns(3.0)).azimuth_deg, 20.0, 5.0);
  EXPECT_EQ(r.streams(), 2U);  // hers is her own
}

// A voice back where it was (front_back_memory_ms): the talker behind at 150° found while the body
// turned (0° -> 40°), silent for 1 s (the stream ends after its 500 ms keep-alive), speaks again
// from there with the body still: the new stream is behind, at 150° (±5°), from its first events,
// not at the front image 110° (40° + 70°) - though its side is still unresolved (no turn yet).
// Another voice from there (F0 ×1.3), or the same voice after the memory, starts in front.
TEST(FrontBack, AVoiceBackWhereItWasStartsBehind) {
  struct Case {
    double f0_hz;
    double pause_s;
    bool behind;
  };
  for (const Case c : {Case{150.0, 1.0, true}, Case{195.0, 1.0, false}, Case{150.0, 11.0, false}}) {
    TurningScene r;
    r.play(
        3.0, [](double) { return 150.0; }, turn_40);
    ASSERT_TRUE(r.first().behind());
    const double t0 = 3.0 + c.pause_s;
    std::vector<std::uint64_t> ended;
    r.formation.expire(testing::s_to_ns(3.6), ended);  // ended after its 500 ms keep-alive
    ASSERT_EQ(ended.size(), 1U);
    r.formation.expire(testing::s_to_ns(t0 - 0.1), ended);  // the ticks of the pause
    for (int k = 0; k < 8; ++k) {
      Observation o = heard(t0 + 0.03 * k, 150.0, 40.0, k);
      o.f0_hz = c.f0_hz;
      r.formation.connect({o});
    }
    const Stream& again = *r.formation.streams().back();
    ASSERT_NE(&again, &r.first()) << "a new stream";
    EXPECT_EQ(again.behind(), c.behind) << c.f0_hz << " Hz after " << c.pause_s << " s";
    EXPECT_NEAR(again.position_at(testing::s_to_ns(t0 + 0.21)).azimuth_deg,
                c.behind ? 150.0 : 110.0, 5.0);
    EXPECT_FALSE(again.side_resolved());
    EXPECT_EQ(r.formation.stats().started_behind, c.behind ? 1U : 0U);
  }
}

// Off in config: the stream follows the front reading, the mirror moving with the turn (at the
// end yaw 40° + heard 70° = 110°, not the talker's 150°).
TEST(FrontBack, CanBeTurnedOff) {
  FormationSettings settings;
  settings.resolve_front_back = false;
  DeassociationRules deassociation;
  StreamFormation off{settings, deassociation};
  for (int k = 0; 0.03 * k <= 3.0 + 1e-9; ++k)
    off.connect({heard(0.03 * k, 150.0, turn_40(0.03 * k), k)});
  ASSERT_FALSE(off.streams().empty());
  EXPECT_FALSE(off.streams().front()->behind());
  EXPECT_NEAR(off.streams().front()->position_at(testing::s_to_ns(3.0)).azimuth_deg, 110.0, 5.0);
  // Nothing will tell the sides apart: no turn is asked for.
  EXPECT_TRUE(off.streams().front()->side_resolved());
}

}  // namespace
}  // namespace sigtrack::association

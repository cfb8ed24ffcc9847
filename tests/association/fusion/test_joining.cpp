// Joining (AssociationRules::publish_joining): a young stream within the lower-level gate of an
// older one is published as joining it while the papers' 50 %-of-1 s rule accumulates, at most
// for the window from its first such tick; the rule itself is unchanged.
#include <gtest/gtest.h>

#include "../support/driver.hpp"
#include "sigtrack/sim/score_adapters.hpp"

namespace sigtrack::association {
namespace {

using testing::Driver;
using testing::face;
using testing::of_kind;
using testing::sound;

AssociationSettings exact() {
  AssociationSettings s;
  s.formation.position_fit_ms = 0.0;
  s.formation.merge_duplicates = false;
  return s;
}

// A talker heard at 0° from 0 s; his face seen 5° off (inside the ±10°) from 1 s. The face stream,
// confirmed at its second event (1.15 s), joins the sound stream until the rule associates them
// (more than 5 of the 10 ticks of the window: 6 ticks later); it is never a person of its own.
TEST(Joining, AFaceInTheGateJoinsTheSoundStreamUntilTheRuleAssociatesThem) {
  Driver d(exact());
  d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 0.0); });
  d.every(1.0, 3.0, 0.15, [](double t) { return face(t, 5.0, 2.0, "mr_a"); });
  bool joined = false, associated = false;
  for (double t = 1.0; t < 2.9; t += 0.1) {
    d.process_until(t);
    const auto faces = of_kind(d.last(), v1::STREAM_FACE);
    const auto sounds = of_kind(d.last(), v1::STREAM_SOUND);
    if (faces.empty()) continue;
    ASSERT_EQ(sounds.size(), 1U);
    if (faces[0].association_id() != 0) {
      associated = true;
      EXPECT_EQ(faces[0].joining_id(), 0U) << t;  // a member now, no longer joining
    } else {
      EXPECT_FALSE(associated) << t;  // no way back
      EXPECT_EQ(faces[0].joining_id(), sounds[0].id()) << t;
      joined = true;
      // The scorer counts one person: the sound stream.
      const auto h = sim::hypotheses_from_snapshot(d.last());
      ASSERT_EQ(h.size(), 1U) << t;
      EXPECT_EQ(h[0].id, sounds[0].id());
    }
  }
  EXPECT_TRUE(joined);
  EXPECT_TRUE(associated);
}

// With a rule that can never fire (more than 100 % of the window), the face joins for the window
// (1 s) from its first tick in the gate, and is its own track after that.
TEST(Joining, AStreamTheRuleDoesNotAssociateWithinTheWindowIsItsOwnTrackAgain) {
  AssociationSettings s = exact();
  s.association.min_close_fraction = 1.0;
  Driver d(s);
  d.every(0.0, 4.0, 0.03, [](double t) { return sound(t, 0.0); });
  d.every(1.0, 4.0, 0.15, [](double t) { return face(t, 5.0, 2.0, "mr_a"); });
  double first_joining = -1.0, last_joining = -1.0;
  for (double t = 1.0; t < 3.9; t += 0.1) {
    d.process_until(t);
    const auto faces = of_kind(d.last(), v1::STREAM_FACE);
    if (faces.empty()) continue;
    EXPECT_EQ(faces[0].association_id(), 0U);
    if (faces[0].joining_id() != 0) {
      if (first_joining < 0) first_joining = t;
      last_joining = t;
    }
  }
  ASSERT_GE(first_joining, 0.0);
  // Ticks every 0.1 s: the first and last joining ticks are the window apart (±half a tick for
  // the loop's floating-point times).
  EXPECT_NEAR(last_joining - first_joining, 1.0, 0.05);
  EXPECT_EQ(sim::hypotheses_from_snapshot(d.last()).size(), 2U);
}

// A face outside the gate (11°) does not join; nor does anything when joining is off.
TEST(Joining, NotOutsideTheGateNorWhenOff) {
  for (const auto& [az, on] : std::vector<std::pair<double, bool>>{{11.0, true}, {5.0, false}}) {
    AssociationSettings s = exact();
    s.association.publish_joining = on;
    Driver d(s);
    d.every(0.0, 3.0, 0.03, [](double t) { return sound(t, 0.0); });
    d.every(1.0, 3.0, 0.15, [&](double t) { return face(t, az, 2.0, "mr_a"); });
    for (double t = 1.0; t < 2.9; t += 0.1) {
      d.process_until(t);
      for (const auto& f : of_kind(d.last(), v1::STREAM_FACE))
        EXPECT_EQ(f.joining_id(), 0U) << az << " " << on << " " << t;
    }
  }
}

}  // namespace
}  // namespace sigtrack::association

// Paper 1 §4.4 steps 1-3 on association streams:
//   1. "Focus of attention changes to a new association stream."
//   2. "If one of the visual and auditory stream of an associated stream terminates ...,
//      association continues."
//   3. "If this state continues for a particular time, say 3 seconds, the focus of attention may
//      change: (a) to one of associated streams, (b) if no associated stream is found, to one of
//      auditory streams, (c) otherwise to one of visual streams."
#include <gtest/gtest.h>

#include <algorithm>

#include "../support/snapshots.hpp"

namespace sigtrack::attention {
namespace {

using namespace testing;
using MC = v1::MotorCommand;

// Step 1, the same source: the focused sound becomes a member of an association stream; the
// association takes the focus once it has lasted switch_confirm_ms (300 ms: an association made
// and broken at once must not move the focus back and forth).
TEST(AttentionStep1, FocusFollowsItsSoundIntoTheNewAssociation) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 2.0, {sound(1, 40)}, 40.0);
  ASSERT_EQ(c.focus_stream_id(), 1u);
  const std::vector<v1::Stream> s = {sound(1, 40.5), face(2, 41), association(10, 41, {1, 2})};
  auto d = hold_scene(c, 2.1, 2.3, s, 40.0);
  EXPECT_EQ(d.focus_stream_id, 1u) << d.reason;
  d = hold_scene(c, 2.4, 2.4, s, 40.0);
  EXPECT_EQ(d.rule, MC::RULE_FOLLOW_ASSOCIATION) << d.reason;
  EXPECT_EQ(d.focus_stream_id, 10u);
  EXPECT_EQ(d.focus_class, MC::FOCUS_ASSOCIATED);
  EXPECT_TRUE(d.changed);
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, 40.0);  // 41 deg is inside the 2 deg deadband
}

// The focused stream ends and an association holds it: that association at once.
TEST(AttentionStep1, AnEndedFocusGoesToTheAssociationThatHoldsIt) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 2.0, {sound(1, 40), face(4, -20)}, 40.0);
  const auto d = c.decide(
      snapshot(2.1, {face(2, 41), association(10, 41, {1, 2}), face(4, -20)}, 40.0), at_s(2.1));
  EXPECT_EQ(d.rule, MC::RULE_FOLLOW_ASSOCIATION) << d.reason;
  EXPECT_EQ(d.focus_stream_id, 10u);
}

// Step 1, another source: a new association stream takes the focus from a visual one (after
// the hysteresis: min_dwell_ms since the last change, then switch_confirm_ms of winning).
TEST(AttentionStep1, NewAssociationTakesTheFocus) {
  const auto cfg = shipped_config();
  FocusController c(cfg);
  hold_scene(c, 0.0, 2.0, {face(5, -30)}, -30.0);
  ASSERT_EQ(c.focus_stream_id(), 5u);
  const std::vector<v1::Stream> s = {face(5, -30), sound(1, 40), face(2, 40),
                                     association(10, 40, {1, 2})};
  auto d = hold_scene(c, 2.1, 2.3, s, -30.0);  // 2.1, 2.2, 2.3: 200 ms of the 300 ms
  EXPECT_EQ(d.focus_stream_id, 5u);
  d = hold_scene(c, 2.4, 2.4, s, -30.0);
  EXPECT_EQ(d.rule, MC::RULE_NEW_ASSOCIATION) << d.reason;
  EXPECT_EQ(d.focus_stream_id, 10u);
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, 40.0);
}

// Step 1 over the priority when the body is not turning: the focus is a sound that is already
// in front (body on target), a talking person elsewhere is seen and heard.
TEST(AttentionStep1, NewAssociationTakesTheFocusFromASoundInFront) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 2.0, {sound(3, 0)}, 0.0);
  ASSERT_EQ(c.focus_stream_id(), 3u);
  const auto d = hold_scene(
      c, 2.1, 3.0, {sound(3, 0), sound(1, 25), face(2, 25), association(10, 25, {1, 2})}, 0.0);
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_KEEP);  // switched at 2.4 s, tracked since
}

std::vector<v1::Stream> a_with_face(v1::StreamState face_state) {
  return {sound(1, 30), face(2, 30, face_state), association(10, 30, {1, 2}), sound(3, 70),
          face(4, -40), sound(5, -40),           association(20, -40, {4, 5})};
}

// Step 2: the face of the focused association is dormant (occluded): the focus stays, even
// with another associated stream around.
TEST(AttentionStep2, AssociationWithADormantMemberKeepsTheFocus) {
  FocusController c(shipped_config());
  // Association 10 is taken first (it is nearer the body than 20; sound 3, above both by
  // priority, is still too young to attend, and so older than the focus afterwards).
  hold_scene(c, 0.0, 0.0,
             {sound(1, 30), face(2, 30), association(10, 30, {1, 2}), young(sound(3, 70)),
              face(4, -40), sound(5, -40), association(20, -40, {4, 5})},
             30.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  hold_scene(c, 0.1, 2.0, a_with_face(v1::STREAM_ACTIVE), 30.0);
  const auto d = hold_scene(c, 2.1, 4.5, a_with_face(v1::STREAM_DORMANT), 30.0);
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_KEEP_ASSOCIATION);
  EXPECT_NE(d.reason.find("visual"), std::string::npos) << d.reason;
}

// Step 2 needs a side that still observes the person. The focus is a talker heard, not seen,
// named by voice (association 10: sound 1 and the speaker stream 7); the talker falls silent
// (sound 1 dormant) and another starts elsewhere (sound 3, out of view). The speaker stream stays
// active: it takes every talker's events, so it says nothing about talker 1. Nothing observes
// talker 1 any more, so the focus goes to the new talker once the silence has lasted
// unobserved_release_ms (1 s: longer than a pause between phrases), not after step 3's 3 s. At
// the edge: quiet for 0.9 s it is kept, for 1.0 s it has moved.
TEST(AttentionStep2, AnAssociationWithNoSideLeftLosesTheFocusAfterAPause) {
  const auto cfg = shipped_config();
  ASSERT_DOUBLE_EQ(cfg.unobserved_release_ms, 1000.0);
  FocusController c(cfg);
  hold_scene(c, 0.0, 0.0, {sound(1, 30), speaker(7), association(10, 30, {1, 7})}, 30.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  hold_scene(c, 0.1, 1.0, {sound(1, 30), speaker(7), association(10, 30, {1, 7})}, 30.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  const auto quiet = std::vector<v1::Stream>{sound(1, 30, v1::STREAM_DORMANT), speaker(7),
                                             association(10, 30, {1, 7}), sound(3, -60)};
  auto d = hold_scene(c, 1.1, 2.0, quiet, 30.0);  // quiet since 1.1 s: 0.9 s
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  d = c.decide(snapshot(2.1, quiet, 30.0), at_s(2.1));
  EXPECT_EQ(d.focus_stream_id, 3u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_FOCUS_LOST) << d.reason;
  EXPECT_TRUE(d.changed);
}

// The talker of a sound-only association pauses while a face is seen at its place (its own face
// stream, not yet a member: association takes more than half of 1 s) and another person is seen
// elsewhere, nearer the body's yaw: after the pause the focus goes to the face at the
// association's place, not to the other person (seen in a closed-loop run of paper 2's scene:
// the head swung between the two at every pause).
TEST(AttentionStep2, AfterAPauseTheFocusStaysAtItsPlace) {
  FocusController c(shipped_config());
  const auto talking = std::vector<v1::Stream>{sound(1, -46),
                                               speaker(7),
                                               association(10, -46, {1, 7}),
                                               face(4, -44),
                                               association(20, 24, {2, 3}),
                                               face(2, 24),
                                               face(3, 25)};
  hold_scene(c, 0.0, 1.0, talking, -46.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  auto quiet = talking;
  quiet[0] = sound(1, -46, v1::STREAM_DORMANT);
  std::vector<FocusDecision> all;
  hold_scene(c, 1.1, 2.2, quiet, 0.0, &all);
  const auto change = std::find_if(all.begin(), all.end(), [](const auto& x) { return x.changed; });
  ASSERT_NE(change, all.end());
  EXPECT_EQ(change->focus_stream_id, 4u) << change->reason;
  EXPECT_NE(change->reason.find("at its place"), std::string::npos) << change->reason;
  EXPECT_EQ(all.back().focus_stream_id, 4u) << all.back().reason;
}

// Two associations that both lack every side (sound 1 and face 2 dormant; seen in a closed-loop
// run: the focus alternated between them at every snapshot for 0.8 s): the focus stays where it
// is, and goes to a stream that observes somebody as soon as there is one (sound 3).
TEST(AttentionStep2, TheFocusLeavesAnUnobservedAssociationOnlyForAnObservedStream) {
  FocusController c(shipped_config());
  const auto live = std::vector<v1::Stream>{sound(1, 30), association(10, 30, {1, 7}), speaker(7),
                                            face(2, 60),  association(20, 60, {2, 8}), face(8, 61)};
  hold_scene(c, 0.0, 1.0, live, 30.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  const auto silent =
      std::vector<v1::Stream>{sound(1, 30, v1::STREAM_DORMANT), association(10, 30, {1, 7}),
                              speaker(7, v1::STREAM_DORMANT),   face(2, 60, v1::STREAM_DORMANT),
                              association(20, 60, {2, 8}),      face(8, 61, v1::STREAM_DORMANT)};
  for (double t = 1.1; t < 2.6; t += 0.1) {  // past unobserved_release_ms
    const auto d = c.decide(snapshot(t, silent, 30.0), at_s(t));
    EXPECT_EQ(d.focus_stream_id, 10u) << t << " " << d.reason;
  }
  auto with_new = silent;
  with_new.push_back(sound(3, -40));
  const auto d = c.decide(snapshot(2.6, with_new, 30.0), at_s(2.6));
  EXPECT_EQ(d.focus_stream_id, 3u) << d.reason;
}

// The same silence while the person is still seen (face 2 live): step 2 keeps the association,
// the active speaker stream notwithstanding (its auditory side is the dormant sound stream). The
// other stream is a face elsewhere: a new sound would take the focus by priority anyway (sound
// over associated, paper 2 §3.6), whatever step 2 says.
TEST(AttentionStep2, ASilentTalkerStillSeenKeepsTheFocus) {
  FocusController c(shipped_config());
  const auto talking = std::vector<v1::Stream>{sound(1, 30), face(2, 30), speaker(7),
                                               association(10, 30, {1, 2, 7})};
  hold_scene(c, 0.0, 1.0, talking, 30.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  const auto d = hold_scene(c, 1.1, 2.0,
                            {sound(1, 30, v1::STREAM_DORMANT), face(2, 30), speaker(7),
                             association(10, 30, {1, 2, 7}), face(3, -60)},
                            30.0);
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_KEEP_ASSOCIATION) << d.reason;
  EXPECT_NE(d.reason.find("auditory"), std::string::npos) << d.reason;
}

// A face named by voice alone (face 2 and the speaker stream, no sound stream): the speaker
// stream is its auditory side, live while it gets events; nothing is missing.
TEST(AttentionStep2, AFaceNamedByVoiceIsWhole) {
  FocusController c(shipped_config());
  const auto d =
      hold_scene(c, 0.0, 2.0, {face(2, 30), speaker(7), association(10, 30, {2, 7})}, 30.0);
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_KEEP) << d.reason;
}

// Step 3 at its edge: dormant from 2.0 s; at 2.0 + 2.9 s the focus is kept, at 2.0 + 3.1 s it
// has moved, by (a): the other associated stream, although the sound 3 ranks higher by priority.
TEST(AttentionStep3, AfterThreeSecondsTheFocusChangesToAnAssociatedStream) {
  const auto cfg = shipped_config();
  ASSERT_DOUBLE_EQ(cfg.focus_hold_ms, 3000.0);  // paper 1 §4.4: "say 3 seconds"
  FocusController c(cfg);
  hold_scene(c, 0.0, 0.0,
             {sound(1, 30), face(2, 30), association(10, 30, {1, 2}), young(sound(3, 70)),
              face(4, -40), sound(5, -40), association(20, -40, {4, 5})},
             30.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  hold_scene(c, 0.1, 1.9, a_with_face(v1::STREAM_ACTIVE), 30.0);
  auto d = hold_scene(c, 2.0, 4.9, a_with_face(v1::STREAM_DORMANT), 30.0);
  EXPECT_EQ(d.focus_stream_id, 10u) << "2.9 s: " << d.reason;
  d = hold_scene(c, 5.0, 5.1, a_with_face(v1::STREAM_DORMANT), 30.0);
  EXPECT_EQ(d.focus_stream_id, 20u) << "3.1 s: " << d.reason;
  EXPECT_EQ(d.focus_class, MC::FOCUS_ASSOCIATED);
}

// Step 3 (b) and (c): with no other associated stream, an auditory one; with none, a visual one;
// with nothing else at all, the focus stays.
TEST(AttentionStep3, ThenAuditoryThenVisualThenNothing) {
  struct Case {
    std::vector<v1::Stream> others;
    std::uint64_t expected;
  };
  const std::vector<Case> cases = {
      {{face(4, -40), sound(3, 70)}, 3u},  // (b)
      {{face(4, -40)}, 4u},                // (c)
      {{}, 10u},                           // nothing else: keep
  };
  for (const auto& k : cases) {
    FocusController c(shipped_config());
    std::vector<v1::Stream> base = {sound(1, 30), face(2, 30), association(10, 30, {1, 2})};
    for (const auto& o : k.others) base.push_back(young(o));  // older than the focus
    hold_scene(c, 0.0, 0.0, base, 30.0);
    ASSERT_EQ(c.focus_stream_id(), 10u);
    std::vector<v1::Stream> s = {sound(1, 30), face(2, 30, v1::STREAM_DORMANT),
                                 association(10, 30, {1, 2})};
    s.insert(s.end(), k.others.begin(), k.others.end());
    std::vector<FocusDecision> all;
    const auto d = hold_scene(c, 0.1, 3.3, s, 30.0, &all);
    EXPECT_EQ(d.focus_stream_id, k.expected) << d.reason;
    std::vector<FocusDecision> changes;
    for (const auto& x : all)
      if (x.changed) changes.push_back(x);
    if (k.expected != 10u) {
      // Dormant from 0.1 s: the change comes at 0.1 + 3.0 s, by step 3.
      ASSERT_EQ(changes.size(), 1u);
      EXPECT_EQ(changes[0].rule, MC::RULE_HOLD_EXPIRED) << changes[0].reason;
      EXPECT_EQ(changes[0].time_ns, at_s(3.1));
    } else {
      EXPECT_TRUE(changes.empty());
      EXPECT_EQ(d.rule, MC::RULE_KEEP_ASSOCIATION);
    }
  }
}

// "If this state continues": a member that comes back restarts the 3 s.
TEST(AttentionStep3, AMemberThatComesBackRestartsTheHold) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 0.0,
             {sound(1, 30), face(2, 30), association(10, 30, {1, 2}), young(sound(3, 70)),
              face(4, -40), sound(5, -40), association(20, -40, {4, 5})},
             30.0);
  hold_scene(c, 0.1, 2.5, a_with_face(v1::STREAM_DORMANT), 30.0);  // 2.4 s dormant
  hold_scene(c, 2.6, 2.6, a_with_face(v1::STREAM_ACTIVE), 30.0);   // back for one tick
  const auto d = hold_scene(c, 2.7, 5.5, a_with_face(v1::STREAM_DORMANT), 30.0);  // 2.8 s
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
}

// The association ends (association de-associated it) while a side was missing: step 3 by the
// release order, and among the auditory streams its own former sound first (the same person),
// although sound 3 is nearer the body.
TEST(AttentionStep3, AnEndedAssociationLeavesTheFocusOnItsOwnMember) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 0.0,
             {sound(1, 30), face(2, 30), association(10, 30, {1, 2}), young(sound(3, 5))}, 0.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  hold_scene(
      c, 0.1, 2.0,
      {sound(1, 30), face(2, 30, v1::STREAM_DORMANT), association(10, 30, {1, 2}), sound(3, 5)},
      0.0);
  ASSERT_EQ(c.focus_stream_id(), 10u);
  const auto d = c.decide(snapshot(2.1, {sound(1, 30), sound(3, 5)}, 0.0), at_s(2.1));
  EXPECT_EQ(d.rule, MC::RULE_HOLD_EXPIRED) << d.reason;
  EXPECT_EQ(d.focus_stream_id, 1u) << d.reason;
}

}  // namespace
}  // namespace sigtrack::attention

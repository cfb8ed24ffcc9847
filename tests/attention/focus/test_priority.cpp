// The papers' priorities (paper 1 §4.4, paper 2 §3.6): "an auditory stream has the highest
// priority, an associated stream has the second priority, and a visual stream has the third",
// when a focus is taken, when it is lost, and when a new stream of higher priority appears from
// elsewhere (paper 2 §4, t6).
#include <gtest/gtest.h>

#include "../support/snapshots.hpp"

namespace sigtrack::attention {
namespace {

using namespace testing;
using MC = v1::MotorCommand;

TEST(AttentionPriority, ShippedOrderIsThePapers) {
  const auto cfg = shipped_config();
  EXPECT_EQ(cfg.priority[0], MC::FOCUS_SOUND);
  EXPECT_EQ(cfg.priority[1], MC::FOCUS_ASSOCIATED);
  EXPECT_EQ(cfg.priority[2], MC::FOCUS_VISUAL);
}

TEST(AttentionPriority, IdleWithoutStreamsHoldsTheBodyYaw) {
  FocusController c(shipped_config());
  const auto d = c.decide(snapshot(0.0, {}, 12.5), 0);
  EXPECT_EQ(d.rule, MC::RULE_IDLE);
  EXPECT_EQ(d.focus_stream_id, 0u);
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, 12.5);
  EXPECT_FALSE(d.changed);
}

TEST(AttentionPriority, SoundBeforeAssociatedBeforeVisual) {
  // Sound 1 (unseen), association 10 of sound 2 and face 3, face 4 alone.
  const std::vector<v1::Stream> all = {sound(1, 80), sound(2, 10), face(3, 10),
                                       association(10, 10, {2, 3}), face(4, -20)};
  {
    FocusController c(shipped_config());
    const auto d = c.decide(snapshot(1.0, all), at_s(1.0));
    EXPECT_EQ(d.rule, MC::RULE_ACQUIRE);
    EXPECT_EQ(d.focus_stream_id, 1u);
    EXPECT_EQ(d.focus_class, MC::FOCUS_SOUND);
    EXPECT_DOUBLE_EQ(d.target_yaw_deg, 80.0);
    EXPECT_TRUE(d.changed);
  }
  {  // without the unseen sound: the associated stream, not its members
    FocusController c(shipped_config());
    const auto d = c.decide(
        snapshot(1.0, {sound(2, 10), face(3, 10), association(10, 10, {2, 3}), face(4, -20)}),
        at_s(1.0));
    EXPECT_EQ(d.focus_stream_id, 10u);
    EXPECT_EQ(d.focus_class, MC::FOCUS_ASSOCIATED);
  }
  {  // only a face
    FocusController c(shipped_config());
    const auto d = c.decide(snapshot(1.0, {face(4, -20)}), at_s(1.0));
    EXPECT_EQ(d.focus_stream_id, 4u);
    EXPECT_EQ(d.focus_class, MC::FOCUS_VISUAL);
  }
  {  // the order is the config's: reversed, the face wins
    auto cfg = shipped_config();
    cfg.priority = {MC::FOCUS_VISUAL, MC::FOCUS_ASSOCIATED, MC::FOCUS_SOUND};
    FocusController c(cfg);
    EXPECT_EQ(c.decide(snapshot(1.0, all), at_s(1.0)).focus_stream_id, 4u);
  }
}

TEST(AttentionPriority, AssociationOfSoundAndSpeakerIsAuditoryAndSpeakerAloneHasNoDirection) {
  FocusController c(shipped_config());
  // Speaker 5 alone: nothing to turn to. Association 11 of sound 6 and speaker 7: auditory only,
  // so it ranks above the associated stream 10.
  auto d = c.decide(snapshot(1.0, {speaker(5)}), at_s(1.0));
  EXPECT_EQ(d.rule, MC::RULE_IDLE);
  FocusController c2(shipped_config());
  d = c2.decide(snapshot(1.0, {sound(2, 10), face(3, 10), association(10, 10, {2, 3}),
                               sound(6, -40), speaker(7), association(11, -40, {6, 7})}),
                at_s(1.0));
  EXPECT_EQ(d.focus_stream_id, 11u);
  EXPECT_EQ(d.focus_class, MC::FOCUS_SOUND);
}

TEST(AttentionPriority, ALoneFalseAlarmDoesNotTurnTheHead) {
  const auto cfg = shipped_config();
  ASSERT_DOUBLE_EQ(cfg.min_stream_span_ms, 150.0);
  // Events spanning 140 ms: not yet; 160 ms: attended.
  FocusController c(cfg);
  auto d =
      c.decide(snapshot(1.0, {stream(1, v1::STREAM_SOUND, 50, {}, v1::STREAM_ACTIVE, 1.0, 0.140)}),
               at_s(1.0));
  EXPECT_EQ(d.rule, MC::RULE_IDLE);
  d = c.decide(snapshot(1.1, {stream(1, v1::STREAM_SOUND, 50, {}, v1::STREAM_ACTIVE, 1.1, 0.160)}),
               at_s(1.1));
  EXPECT_EQ(d.rule, MC::RULE_ACQUIRE);
  EXPECT_EQ(d.focus_stream_id, 1u);
}

// Paper 2 §4, t6: tracking A's association, B starts talking out of sight: SIG turns to B.
TEST(AttentionPriority, NewSoundElsewhereTakesTheFocusFromAnAssociation) {
  const auto cfg = shipped_config();
  FocusController c(cfg);
  const std::vector<v1::Stream> a = {sound(1, 30), face(2, 30), association(10, 30, {1, 2})};
  auto d = hold_scene(c, 0.0, 5.0, a);
  ASSERT_EQ(d.focus_stream_id, 10u);
  auto with_b = a;
  with_b.push_back(sound(3, -60));
  // B's sound from 5.1 s: a challenger for switch_confirm_ms (300 ms) first.
  d = hold_scene(c, 5.1, 5.3, with_b);
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  d = hold_scene(c, 5.4, 5.4, with_b);
  EXPECT_EQ(d.focus_stream_id, 3u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_PRIORITY);
  EXPECT_TRUE(d.changed);
  EXPECT_EQ(d.previous_focus_stream_id, 10u);
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, -60.0);
}

// A new sound within same_direction_deg (10 deg) of the focus is its own source (A's next
// phrase), not a reason to turn: 9 deg away it is ignored, 11 deg away it takes the focus.
TEST(AttentionPriority, NewSoundInTheFocusDirectionIsTheSameSource) {
  const auto cfg = shipped_config();
  ASSERT_DOUBLE_EQ(cfg.same_direction_deg, 10.0);
  for (const double offset : {9.0, 11.0}) {
    FocusController c(cfg);
    const std::vector<v1::Stream> a = {sound(1, 30), face(2, 30), association(10, 30, {1, 2})};
    hold_scene(c, 0.0, 5.0, a);
    auto with_new = a;
    with_new.push_back(sound(3, 30 + offset));
    const auto d = hold_scene(c, 5.1, 8.0, with_new);
    EXPECT_EQ(d.focus_stream_id, offset < 10 ? 10u : 3u) << offset << ": " << d.reason;
  }
}

TEST(AttentionPriority, ASoundThatWasThereBeforeTheFocusDoesNotPreempt) {
  // Sound 3 has the focus; a new association 20 takes it (step 1); sound 3, older than that
  // focus, ranks higher but must not pull the focus back (it would flip-flop forever).
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 2.0, {sound(3, -60)}, -60.0);
  ASSERT_EQ(c.focus_stream_id(), 3u);
  std::vector<FocusDecision> all;
  const auto d = hold_scene(c, 2.1, 12.0,
                            {sound(3, -60), sound(1, 30), face(2, 30), association(20, 30, {1, 2})},
                            -60.0, &all);
  int changes = 0;
  for (const auto& x : all) changes += x.changed ? 1 : 0;
  EXPECT_EQ(d.focus_stream_id, 20u) << d.reason;
  EXPECT_EQ(changes, 1);
}

TEST(AttentionPriority, LostFocusGoesToTheBestStreamAtOnce) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 2.0, {sound(1, 40), face(4, -20)});
  ASSERT_EQ(c.focus_stream_id(), 1u);
  auto d = c.decide(snapshot(2.1, {sound(1, 40, v1::STREAM_ENDED), face(4, -20)}), at_s(2.1));
  EXPECT_EQ(d.rule, MC::RULE_FOCUS_LOST);
  EXPECT_EQ(d.focus_stream_id, 4u);
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, -20.0);
  // Then the face goes too: nothing left, the target holds where it was.
  d = c.decide(snapshot(2.2, {}, -15.0), at_s(2.2));
  EXPECT_EQ(d.rule, MC::RULE_FOCUS_LOST);
  EXPECT_EQ(d.focus_stream_id, 0u);
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, -20.0);
  d = c.decide(snapshot(2.3, {}, -15.0), at_s(2.3));
  EXPECT_EQ(d.rule, MC::RULE_IDLE);
  EXPECT_FALSE(d.changed);
}

// A lost focus goes first to what is at its place (within same_direction_deg), whatever its
// class: the talker's stream that ended in a pause has its face there (face 6, 4 deg off), and
// an unseen sound elsewhere (sound 5) does not swing the head away although sound ranks first.
// Without anything there, the priorities decide (LostFocusGoesToTheBestStreamAtOnce).
TEST(AttentionPriority, ALostFocusGoesToWhatIsAtItsPlaceFirst) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 2.0, {sound(1, 40), sound(5, -60), face(6, 44)}, 40.0);
  ASSERT_EQ(c.focus_stream_id(), 1u);
  const auto d = c.decide(
      snapshot(2.1, {sound(1, 40, v1::STREAM_ENDED), sound(5, -60), face(6, 44)}, 40.0), at_s(2.1));
  EXPECT_EQ(d.rule, MC::RULE_FOCUS_LOST);
  EXPECT_EQ(d.focus_stream_id, 6u) << d.reason;
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, 44.0);
}

// A stream joining another (sig-association's joining_id: it waits the papers' 50 % of 1 s to
// become a member) is that stream's person: the sound 6 joining association 10 is not an unseen
// talker to turn to, though sound outranks associated. Once it names no live stream it counts.
TEST(AttentionPriority, AJoiningStreamIsNotAnotherTalker) {
  auto joining = sound(6, 12);
  joining.set_joining_id(10);
  {
    FocusController c(shipped_config());
    const auto d =
        c.decide(snapshot(1.0, {sound(2, 10), face(3, 10), association(10, 10, {2, 3}), joining}),
                 at_s(1.0));
    EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  }
  {
    FocusController c(shipped_config());
    const auto d = c.decide(snapshot(1.0, {face(3, 10), joining}), at_s(1.0));
    EXPECT_EQ(d.focus_stream_id, 6u) << d.reason;  // association 10 is not in the snapshot
  }
}

}  // namespace
}  // namespace sigtrack::attention

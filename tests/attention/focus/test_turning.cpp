// Paper 1 §4.4 step 4: "In turning the body to associate the auditory stream to visual one, focus
// of attention keeps the same even if a new associated stream is generated."
#include <gtest/gtest.h>

#include "../support/snapshots.hpp"

namespace sigtrack::attention {
namespace {

using namespace testing;
using MC = v1::MotorCommand;

// The body as the motor reports it, one state per tick.
struct Body {
  double yaw_deg;
  double velocity_deg_s;
};

FocusDecision tick(FocusController& c, double t_s, const std::vector<v1::Stream>& s, Body b) {
  c.on_motor_state({b.yaw_deg, b.velocity_deg_s});
  return c.decide(snapshot(t_s, s, b.yaw_deg), at_s(t_s));
}

const std::vector<v1::Stream> kSoundA = {sound(1, 100)};
const std::vector<v1::Stream> kSoundAAndNewB = {sound(1, 100), sound(2, -20), face(3, -20),
                                                association(10, -20, {2, 3})};

TEST(AttentionStep4, KeepsTheSoundWhileTurningThenTheNewAssociationMayWin) {
  FocusController c(shipped_config());
  auto d = tick(c, 0.0, kSoundA, {0, 0});
  ASSERT_EQ(d.focus_stream_id, 1u);
  // Turning at 40 deg/s from 0 to 100 deg; B's association appears at 1.5 s (after the dwell).
  for (int k = 1; k <= 23; ++k) {  // 0.1 .. 2.3 s: yaw up to 92 deg, still > 5 deg to go
    const double t = 0.1 * k;
    d = tick(c, t, t < 1.5 ? kSoundA : kSoundAAndNewB, {4.0 * k, 40});
    ASSERT_EQ(d.focus_stream_id, 1u) << t << " s: " << d.reason;
    EXPECT_EQ(d.rule, MC::RULE_KEEP_WHILE_TURNING) << t << " s: " << d.reason;
    EXPECT_TRUE(d.turning);
  }
  // 2.4 s: at 100 deg, on target (within on_target_deg): no longer turning; B must now win for
  // switch_confirm_ms (300 ms) without a break.
  d = tick(c, 2.4, kSoundAAndNewB, {100, 0});
  EXPECT_FALSE(d.turning);
  EXPECT_EQ(d.focus_stream_id, 1u);
  tick(c, 2.5, kSoundAAndNewB, {100, 0});
  d = tick(c, 2.6, kSoundAAndNewB, {100, 0});
  EXPECT_EQ(d.focus_stream_id, 1u);
  d = tick(c, 2.7, kSoundAAndNewB, {100, 0});
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_NEW_ASSOCIATION);
}

// A body stopped short of the target (at its yaw limit) is no longer turning once it has not
// moved for stall_ms (500 ms): 400 ms after it stopped still turning, 600 ms after not.
TEST(AttentionStep4, ABodyStalledAtItsLimitIsNotTurning) {
  const auto cfg = shipped_config();
  ASSERT_DOUBLE_EQ(cfg.stall_ms, 500.0);
  FocusController c(cfg);
  tick(c, 0.0, kSoundA, {0, 0});
  for (int k = 1; k <= 10; ++k) tick(c, 0.1 * k, kSoundA, {6.0 * k, 60});  // 60 deg at 1.0 s
  auto d = tick(c, 1.4, kSoundA, {60, 0});
  EXPECT_TRUE(d.turning) << "0.4 s after the last motion: " << d.reason;
  d = tick(c, 1.6, kSoundA, {60, 0});
  EXPECT_FALSE(d.turning) << "0.6 s after the last motion: " << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_KEEP);
}

// Paper 2's A behind the yaw limit, walking: the target follows him in deadband steps of ~2.5
// deg while the body stays at 60 deg; those small steps do not restart the stall clock.
TEST(AttentionStep4, TrackingAMovingSoundFromAStalledBodyIsNotTurning) {
  FocusController c(shipped_config());
  tick(c, 0.0, {sound(1, 100)}, {60, 0});
  FocusDecision d;
  for (int k = 1; k <= 10; ++k) d = tick(c, 0.1 * k, {sound(1, 100 - 0.5 * k)}, {60, 0});
  EXPECT_LT(d.target_yaw_deg, 100.0 - 2.0);  // the target did move (95 deg by 1.0 s)
  EXPECT_FALSE(d.turning) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_KEEP);
}

TEST(AttentionStep4, CanBeSwitchedOff) {
  auto cfg = shipped_config();
  cfg.keep_focus_while_turning = false;
  FocusController c(cfg);
  tick(c, 0.0, kSoundA, {0, 0});
  FocusDecision d;
  for (int k = 1; k <= 20; ++k)
    d = tick(c, 0.1 * k, k < 15 ? kSoundA : kSoundAAndNewB, {3.0 * k, 30});
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;  // 1.5 s + 300 ms, still turning
}

// The association that holds the focused sound is the same source: it may take the focus while
// turning (that is what the turn is for).
TEST(AttentionStep4, TheFocusesOwnAssociationMayTakeItWhileTurning) {
  FocusController c(shipped_config());
  tick(c, 0.0, kSoundA, {0, 0});
  tick(c, 0.5, kSoundA, {20, 40});
  const std::vector<v1::Stream> s = {sound(1, 100), face(3, 100), association(10, 100, {1, 3})};
  FocusDecision d;
  for (int k = 6; k <= 9; ++k) d = tick(c, 0.1 * k, s, {4.0 * k, 40});  // 300 ms of winning
  EXPECT_EQ(d.focus_stream_id, 10u) << d.reason;
  EXPECT_EQ(d.rule, MC::RULE_FOLLOW_ASSOCIATION);
}

// Only a sound focus is "turning to bring a sound into view": turning towards an associated
// stream is tracking, and the rules apply as usual.
TEST(AttentionStep4, OnlyForASoundFocus) {
  FocusController c(shipped_config());
  const auto d = tick(c, 0.0, {sound(2, 90), face(3, 90), association(10, 90, {2, 3})}, {0, 40});
  EXPECT_EQ(d.focus_stream_id, 10u);
  EXPECT_FALSE(d.turning);
  const auto d2 = tick(c, 0.1, {sound(2, 90), face(3, 90), association(10, 90, {2, 3})}, {4, 40});
  EXPECT_EQ(d2.rule, MC::RULE_KEEP);
}

}  // namespace
}  // namespace sigtrack::attention

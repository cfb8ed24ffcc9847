// Hysteresis (ours; paper 2 §4: "smooth human tracking in spite of fine vibration of stream
// direction"): a challenger must win for switch_confirm_ms without a break, a new focus is kept
// min_dwell_ms against streams from elsewhere, and the target moves only beyond a deadband.
// Above all: two streams winning by turns, by tiny margins, do not flicker the focus.
#include <gtest/gtest.h>

#include "../support/snapshots.hpp"

namespace sigtrack::attention {
namespace {

using namespace testing;
using MC = v1::MotorCommand;

const std::vector<v1::Stream> kA = {sound(1, 30), face(2, 30), association(10, 30, {1, 2})};

std::vector<v1::Stream> with(std::vector<v1::Stream> s, std::initializer_list<v1::Stream> more) {
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

int changes(const std::vector<FocusDecision>& all) {
  int n = 0;
  for (const auto& d : all) n += d.changed ? 1 : 0;
  return n;
}

TEST(AttentionHysteresis, ConfigIsThreeTicksAndOneSecond) {
  const auto cfg = shipped_config();
  EXPECT_DOUBLE_EQ(cfg.switch_confirm_ms, 300.0);
  EXPECT_DOUBLE_EQ(cfg.min_dwell_ms, 1000.0);
  EXPECT_DOUBLE_EQ(cfg.target_deadband_deg, 2.0);
}

// A challenger for 200 ms (three snapshots 2.0, 2.1, 2.2 s: 200 ms of winning) does not move the
// focus; one that lasts to 300 ms does.
TEST(AttentionHysteresis, AChallengerMustWinForTheConfirmTime) {
  for (const double last_s : {2.2, 2.3}) {
    FocusController c(shipped_config());
    hold_scene(c, 0.0, 1.9, kA, 30.0);
    std::vector<FocusDecision> all;
    hold_scene(c, 2.0, last_s, with(kA, {sound(3, -60)}), 30.0, &all);
    hold_scene(c, last_s + 0.1, 4.0, kA, 30.0, &all);  // the challenger is gone again
    const bool switched = changes(all) > 0;
    EXPECT_EQ(switched, last_s > 2.25) << "challenger until " << last_s << " s";
  }
}

// Two new sounds elsewhere, each nearer the body than the other on alternate snapshots by 0.2
// deg: the focus moves once (to the one that challenged first) and stays there.
TEST(AttentionHysteresis, TwoStreamsWinningByTurnsDoNotFlicker) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 1.9, kA, 0.0);
  std::vector<FocusDecision> all;
  for (int k = 0; k < 60; ++k) {
    const double t = 2.0 + 0.1 * k;
    const bool even = k % 2 == 0;
    const auto s = with(kA, {sound(3, even ? -59.9 : -60.1), sound(4, even ? 60.1 : 59.9)});
    all.push_back(c.decide(snapshot(t, s, 0.0), at_s(t)));
  }
  EXPECT_EQ(changes(all), 1);
  EXPECT_EQ(all.back().focus_stream_id, 3u);  // 3 was nearer at 2.0 s (59.9 < 60.1 deg away)
  EXPECT_EQ(all.back().rule, MC::RULE_KEEP);
}

// A new sound 10.1 / 9.9 deg from the focus by turns (same_direction_deg = 10): it is "from
// elsewhere" on every other snapshot only, never for 300 ms at a stretch: no change.
TEST(AttentionHysteresis, ASoundAtTheSameDirectionGateDoesNotFlicker) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 1.9, kA, 30.0);
  std::vector<FocusDecision> all;
  for (int k = 0; k < 60; ++k) {
    const double t = 2.0 + 0.1 * k;
    const auto s = with(kA, {sound(3, 30 + (k % 2 == 0 ? 10.1 : 9.9))});
    all.push_back(c.decide(snapshot(t, s, 30.0), at_s(t)));
  }
  EXPECT_EQ(changes(all), 0);
  EXPECT_EQ(all.back().focus_stream_id, 10u);
}

// An association that association makes and breaks on alternate snapshots never takes the focus.
TEST(AttentionHysteresis, AFlickeringAssociationDoesNotTakeTheFocus) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 1.9, {face(5, -30)}, -30.0);
  std::vector<FocusDecision> all;
  for (int k = 0; k < 60; ++k) {
    const double t = 2.0 + 0.1 * k;
    std::vector<v1::Stream> s = {face(5, -30), sound(6, 20), face(7, 20)};
    if (k % 2 == 0) s.push_back(association(20 + static_cast<std::uint64_t>(k), 20, {6, 7}));
    all.push_back(c.decide(snapshot(t, s, -30.0), at_s(t)));
  }
  // Sound 6 alone is new and above the visual focus: it takes the focus (PRIORITY) once; the
  // flickering associations of it then count as the same source, and never win 300 ms long.
  EXPECT_LE(changes(all), 1);
  for (const auto& d : all) {
    if (d.changed) {
      EXPECT_EQ(d.rule, MC::RULE_PRIORITY) << d.reason;
    }
  }
}

// After a change the focus is kept min_dwell_ms (1 s) against streams from elsewhere: a sound
// from 0.2 s after the change takes it at 1.0 s + 300 ms, not before.
TEST(AttentionHysteresis, ANewFocusIsKeptForTheDwellTime) {
  FocusController c(shipped_config());
  hold_scene(c, 0.0, 0.0, kA, 30.0);  // focus taken at 0.0 s
  std::vector<FocusDecision> all;
  hold_scene(c, 0.1, 0.1, kA, 30.0, &all);
  hold_scene(c, 0.2, 2.0, with(kA, {sound(3, -60)}), 30.0, &all);
  FocusDecision first_change;
  for (const auto& d : all)
    if (d.changed) {
      first_change = d;
      break;
    }
  EXPECT_EQ(first_change.focus_stream_id, 3u);
  EXPECT_EQ(first_change.time_ns, at_s(1.3));
}

// The target follows the focus's direction only beyond the deadband (2 deg): jitter of +-1.5 deg
// leaves it alone, a step of 2.5 deg moves it.
TEST(AttentionHysteresis, TheTargetIgnoresFineVibration) {
  FocusController c(shipped_config());
  auto d = c.decide(snapshot(0.0, {face(5, 30)}, 30.0), 0);
  ASSERT_DOUBLE_EQ(d.target_yaw_deg, 30.0);
  for (int k = 1; k < 30; ++k) {
    d = c.decide(snapshot(0.1 * k, {face(5, 30 + (k % 2 == 0 ? 1.5 : -1.5))}, 30.0), at_s(0.1 * k));
    ASSERT_DOUBLE_EQ(d.target_yaw_deg, 30.0) << k;
  }
  d = c.decide(snapshot(3.0, {face(5, 32.5)}, 30.0), at_s(3.0));
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, 32.5);
  EXPECT_DOUBLE_EQ(d.focus_azimuth_deg, 32.5);
}

}  // namespace
}  // namespace sigtrack::attention

// Active audition (PROBE_FRONT_BACK): two ears hear a source behind the ears' axis at its front
// image, and sig-association marks such a sound stream front_back_unresolved until the body has
// turned while it was heard. When the focus needs no turn of its own, attention turns the head
// probe_deg one way and back about where it is, until no attendable sound-only stream is
// unresolved, for at most probe_max_ms per stream.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/snapshots.hpp"

namespace sigtrack::attention {
namespace {

using namespace testing;
using MC = v1::MotorCommand;

v1::Stream unresolved(v1::Stream s) {
  s.set_front_back_unresolved(true);
  return s;
}

AttentionConfig probing_config() {
  auto c = shipped_config();
  c.probe_deg = 15.0;
  c.probe_max_ms = 4000.0;
  c.stall_ms = 500.0;
  return c;
}

// A body that turns towards the last command at up to 40 deg/s between yaw limits, one motor
// state per 100 ms tick.
struct Plant {
  double yaw_deg = 0.0;
  double min_deg = -90.0;
  double max_deg = 90.0;
  double velocity_deg_s = 0.0;
  void follow(double target_deg) {
    const double step = std::clamp(target_deg - yaw_deg, -4.0, 4.0);
    const double next = std::clamp(yaw_deg + step, min_deg, max_deg);
    velocity_deg_s = (next - yaw_deg) / 0.1;
    yaw_deg = next;
  }
};

struct Loop {
  FocusController c;
  Plant body;
  double t_s = 0.0;
  FocusDecision last;
  explicit Loop(AttentionConfig cfg, Plant p = {}) : c(std::move(cfg)), body(p) {}
  // One tick: the motor's state, the decision on `streams`, the body following the command.
  const FocusDecision& tick(const std::vector<v1::Stream>& streams) {
    c.on_motor_state({body.yaw_deg, body.velocity_deg_s});
    last = c.decide(snapshot(t_s, streams, body.yaw_deg), at_s(t_s));
    body.follow(last.target_yaw_deg);
    t_s += 0.1;
    return last;
  }
};

TEST(AttentionProbe, AnUnresolvedSoundOnTargetTurnsTheHeadOneWayAndBack) {
  Loop l(probing_config());
  const std::vector<v1::Stream> heard = {unresolved(sound(1, 2.0))};  // 2 deg: no turn needed
  auto d = l.tick(heard);
  ASSERT_EQ(d.focus_stream_id, 1u);
  EXPECT_EQ(d.rule, MC::RULE_ACQUIRE);   // a change of focus is never a probe
  const double center = l.body.yaw_deg;  // on the stream's 2 deg after the first command
  d = l.tick(heard);
  EXPECT_EQ(d.rule, MC::RULE_PROBE_FRONT_BACK) << d.reason;
  EXPECT_EQ(d.focus_stream_id, 1u);  // the focus stays
  // The first leg turns towards the unresolved stream's side, probe_deg about the body.
  EXPECT_NEAR(d.target_yaw_deg, center + 15.0, 1e-9) << d.reason;
  EXPECT_NE(d.reason.find("front from back"), std::string::npos) << d.reason;
  // The legs alternate, each ending once the body has stood still for stall_ms.
  double lo = l.body.yaw_deg, hi = l.body.yaw_deg;
  bool second_leg = false;
  for (int k = 0; k < 35; ++k) {  // 3.5 s, within probe_max_ms
    d = l.tick(heard);
    ASSERT_EQ(d.rule, MC::RULE_PROBE_FRONT_BACK) << l.t_s << " s: " << d.reason;
    lo = std::min(lo, l.body.yaw_deg);
    hi = std::max(hi, l.body.yaw_deg);
    second_leg = second_leg || std::abs(d.target_yaw_deg - (center - 15.0)) < 1e-9;
  }
  EXPECT_TRUE(second_leg);
  EXPECT_NEAR(hi, center + 15.0, 1e-9);
  EXPECT_NEAR(lo, center - 15.0, 1e-9);
}

TEST(AttentionProbe, EndsWhenTheStreamIsResolvedAndTracksItsDirection) {
  Loop l(probing_config());
  l.tick({unresolved(sound(1, 2.0))});
  for (int k = 0; k < 5; ++k) l.tick({unresolved(sound(1, 2.0))});
  ASSERT_EQ(l.last.rule, MC::RULE_PROBE_FRONT_BACK);
  // Resolved behind: the stream is now at its mirror, 178 deg; the focus turns there.
  auto d = l.tick({sound(1, 178.0)});
  EXPECT_NE(d.rule, MC::RULE_PROBE_FRONT_BACK) << d.reason;
  EXPECT_DOUBLE_EQ(d.target_yaw_deg, 178.0);
  EXPECT_EQ(d.focus_stream_id, 1u);
  d = l.tick({sound(1, 178.0)});  // and step 4 holds it while the body turns there
  EXPECT_EQ(d.rule, MC::RULE_KEEP_WHILE_TURNING) << d.reason;
}

TEST(AttentionProbe, WaitsForTheFocussOwnTurn) {
  Loop l(probing_config());
  const std::vector<v1::Stream> heard = {unresolved(sound(1, 60.0))};
  l.tick(heard);
  // Turning to 60 deg at 40 deg/s: 1.5 s, no probe meanwhile (that turn tells front from back).
  for (int k = 0; k < 12; ++k) {
    const auto& d = l.tick(heard);
    ASSERT_NE(d.rule, MC::RULE_PROBE_FRONT_BACK) << l.t_s << " s, body " << l.body.yaw_deg;
    EXPECT_DOUBLE_EQ(d.target_yaw_deg, 60.0);
  }
  // On target and still unresolved (no events while turning, say): now the probe.
  for (int k = 0; k < 5; ++k) l.tick(heard);
  EXPECT_EQ(l.last.rule, MC::RULE_PROBE_FRONT_BACK) << l.last.reason;
}

TEST(AttentionProbe, ABodyStoppedAtItsLimitProbesAwayFromIt) {
  // The body may turn to 10 deg only; the unresolved sound is heard at 30 deg.
  Plant p;
  p.min_deg = -10.0;
  p.max_deg = 10.0;
  Loop l(probing_config(), p);
  const std::vector<v1::Stream> heard = {unresolved(sound(1, 30.0))};
  std::optional<double> first_leg;
  for (int k = 0; k < 20 && !first_leg; ++k)
    if (l.tick(heard).rule == MC::RULE_PROBE_FRONT_BACK) first_leg = l.last.target_yaw_deg;
  ASSERT_TRUE(first_leg.has_value()) << l.last.reason;
  EXPECT_NEAR(l.body.yaw_deg, 10.0, 4.1);     // at (or leaving) the limit
  EXPECT_NEAR(*first_leg, 10.0 - 15.0, 0.5);  // away from the limit: the only way it can turn
}

TEST(AttentionProbe, GivesUpOnAStreamAfterProbeMaxMs) {
  Loop l(probing_config());
  const std::vector<v1::Stream> heard = {unresolved(sound(1, 2.0))};
  l.tick(heard);
  int probing = 0;
  for (int k = 0; k < 80; ++k) probing += l.tick(heard).rule == MC::RULE_PROBE_FRONT_BACK;
  // 4 s of probing at 100 ms a tick, then never again for this stream.
  EXPECT_GE(probing, 39);
  EXPECT_LE(probing, 41);
  EXPECT_EQ(l.last.rule, MC::RULE_KEEP);
  EXPECT_NEAR(l.last.target_yaw_deg, 2.0, 1e-9);
  // Another stream not resolved: probed again.
  const std::vector<v1::Stream> two = {unresolved(sound(1, 2.0)), unresolved(sound(2, -120.0))};
  bool again = false;
  for (int k = 0; k < 20; ++k) again = again || l.tick(two).rule == MC::RULE_PROBE_FRONT_BACK;
  EXPECT_TRUE(again);
}

TEST(AttentionProbe, NotForResolvedSeenOrAssociatedStreams) {
  for (const auto& streams : std::vector<std::vector<v1::Stream>>{
           {sound(1, 2.0)},                                                          // resolved
           {face(3, 2.0)},                                                           // seen
           {unresolved(sound(1, 2.0)), face(3, 2.0), association(10, 2.0, {1, 3})},  // seen too
       }) {
    Loop l(probing_config());
    for (int k = 0; k < 30; ++k) {
      const auto& d = l.tick(streams);
      ASSERT_NE(d.rule, MC::RULE_PROBE_FRONT_BACK) << d.reason;
    }
  }
}

TEST(AttentionProbe, ANewSoundElsewhereStillTakesTheFocus) {
  Loop l(probing_config());
  const std::vector<v1::Stream> a = {unresolved(sound(1, 2.0))};
  for (int k = 0; k < 15; ++k) l.tick(a);  // 1.5 s: past min_dwell_ms, probing
  ASSERT_EQ(l.last.rule, MC::RULE_PROBE_FRONT_BACK);
  // B speaks at 60 deg, seen and heard: a new association, confirmed over 300 ms.
  const std::vector<v1::Stream> ab = {unresolved(sound(1, 2.0)), sound(2, 60.0), face(3, 60.0),
                                      association(10, 60.0, {2, 3})};
  bool moved = false;
  for (int k = 0; k < 6 && !moved; ++k) moved = l.tick(ab).focus_stream_id == 10u;
  EXPECT_TRUE(moved) << l.last.reason;
  EXPECT_EQ(l.last.rule, MC::RULE_NEW_ASSOCIATION);
  EXPECT_DOUBLE_EQ(l.last.target_yaw_deg, 60.0);
}

TEST(AttentionProbe, ZeroDegreesTurnsItOff) {
  auto cfg = probing_config();
  cfg.probe_deg = 0.0;
  Loop l(cfg);
  for (int k = 0; k < 30; ++k)
    ASSERT_NE(l.tick({unresolved(sound(1, 2.0))}).rule, MC::RULE_PROBE_FRONT_BACK);
}

}  // namespace
}  // namespace sigtrack::attention

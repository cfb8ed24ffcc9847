// Paper 2 §4 (Fig. 5-9), closed loop: the scene config/scenes/paper2-two-speakers.yaml rendered at
// the simulator's event level (sim/events, the shipped config/sim-events.yaml noise), its events
// through the association library (config/association.yaml, keeping the sound heard while the
// body turns, as the simulator's event level hears it cleanly), the snapshots through attention
// (config/attention.yaml), and attention's target yaw driving a first-order plant whose yaw the
// simulator renders the next events with. The scene's t1..t10 (its header comment) give the
// expected decisions:
//   t1  1.0 s   A starts talking out of sight (100 deg): SIG turns to A's sound first.
//   t3  ~3.5 s  A walks in front of SIG; face and stereo streams; t4/t5 all associated: SIG keeps
//   A. t6  10.0 s  B starts talking out of sight (-60 deg): SIG turns to B's new sound. t7  ~11.3 s
//   A leaves the view (de-associated); t8 ~12.1 s B in sight; pauses 12.8..15.0 s. t9/t10      B's
//   streams associated: SIG keeps tracking B to the end.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack {
namespace {

using MC = v1::MotorCommand;
using closed_loop::Run;
using closed_loop::Tick;

const Run& closed_loop_run() {
  static const Run r =
      closed_loop::run("paper2-two-speakers.yaml", closed_loop::shipped_settings());
  return r;
}

// Whom the focus is on: the person whose direction is nearest the focus direction, within 15 deg
// (sound events have sigma 5 deg, sim-events.yaml: 3 sigma), else nobody. A person behind the
// ears' axis (|body azimuth| > 90 deg) is heard at the front-back mirror image (two microphones:
// candidates only in +-90 deg, paper 1 §4.1), so that direction counts as theirs too.
std::string attended(const Tick& t) {
  if (t.d.focus_stream_id == 0) return "";
  std::string who;
  double best = 15.0;
  for (const auto& p : t.people) {
    double e = std::abs(geometry::angle_diff_deg(t.d.focus_azimuth_deg, p.world_azimuth_deg));
    if (std::abs(p.body_azimuth_deg) > 90.0) {
      const double mirror_body =
          p.body_azimuth_deg > 0 ? 180.0 - p.body_azimuth_deg : -180.0 - p.body_azimuth_deg;
      const double mirror_world = geometry::wrap_deg(t.body_yaw_deg + mirror_body);
      e = std::min(e, std::abs(geometry::angle_diff_deg(t.d.focus_azimuth_deg, mirror_world)));
    }
    if (e <= best) {
      best = e;
      who = p.name;
    }
  }
  return who;
}

// The fraction of ticks in [from_s, to_s) on `who`.
double share_on(const Run& r, const std::string& who, double from_s, double to_s) {
  int n = 0, on = 0;
  for (const auto& t : r.ticks) {
    if (t.t_s < from_s || t.t_s >= to_s) continue;
    ++n;
    on += attended(t) == who ? 1 : 0;
  }
  return n == 0 ? 0.0 : static_cast<double>(on) / n;
}

std::optional<double> first_time_on(const Run& r, const std::string& who, double from_s) {
  for (const auto& t : r.ticks)
    if (t.t_s >= from_s && attended(t) == who) return t.t_s;
  return std::nullopt;
}

TEST(AttentionPaper2, RunsOverTheWholeScene) {
  const auto& r = closed_loop_run();
  ASSERT_FALSE(r.ticks.empty());
  // 20 s at one snapshot per 100 ms, less association's 200 ms delay at the end.
  EXPECT_GE(r.ticks.size(), 195u);
  EXPECT_GE(r.ticks.back().t_s, 19.7);
  std::cout << "focus changes (time, body yaw, focus, rule, reason):\n" << r.log;
  std::cout << "every second: time, body yaw, focus (class, deg), A and B (true world deg), rule\n";
  for (const auto& t : r.ticks) {
    if (std::abs(t.t_s * 2 - std::round(t.t_s * 2)) > 1e-6) continue;  // every 0.5 s
    std::cout << fmt::format(
        "{:6.2f} s  body {:6.1f}  focus {:3} ({:10}, {:6.1f})  A {:6.1f}  "
        "B {:6.1f}  {}\n",
        t.t_s, t.body_yaw_deg, t.d.focus_stream_id, attention::to_string(t.d.focus_class),
        t.d.focus_azimuth_deg, t.people.at(0).world_azimuth_deg, t.people.at(1).world_azimuth_deg,
        attention::rule_name(t.d.rule));
  }
}

// t1: A's sound first. Nothing is attended before A speaks (1.0 s), and A's sound within 0.8 s
// of it (200 ms association delay, 3 sound events to confirm a stream, 150 ms of events before
// attention takes it, plus slack for misses).
TEST(AttentionPaper2, TurnsToAsSoundFirst) {
  const auto& r = closed_loop_run();
  for (const auto& t : r.ticks)
    if (t.t_s < 1.0) {
      EXPECT_EQ(t.d.focus_stream_id, 0u) << t.t_s << " s\n" << r.log;
    }
  const auto a = first_time_on(r, "mr_a", 0.0);
  ASSERT_TRUE(a.has_value()) << r.log;
  EXPECT_LE(*a, 1.8) << r.log;
  for (const auto& t : r.ticks)
    if (t.t_s >= *a && t.t_s < *a + 0.1) {
      EXPECT_EQ(t.d.focus_class, MC::FOCUS_SOUND) << "A is out of sight: a sound\n" << r.log;
    }
  // The body turns towards A (100 deg) and stops at its 60 deg limit.
  for (const auto& t : r.ticks)
    if (t.t_s >= 3.0 && t.t_s < 3.1) {
      EXPECT_GE(t.body_yaw_deg, 55.0) << r.log;
    }
}

// t3-t5: A comes into sight and is associated; SIG keeps A until B speaks (t6 = 10 s). The focus
// is on A on at least 90 % of the ticks from A's first association to 10.2 s (a 10 % allowance
// for a look at a false alarm never seen in the run; the focus must not go to B before B speaks).
TEST(AttentionPaper2, KeepsAWhileAssociated) {
  const auto& r = closed_loop_run();
  std::optional<double> associated;
  for (const auto& t : r.ticks)
    if (t.d.focus_class == MC::FOCUS_ASSOCIATED && attended(t) == "mr_a") {
      associated = t.t_s;
      break;
    }
  ASSERT_TRUE(associated.has_value()) << r.log;
  // A is in the 60 deg view from ~3.5 s; face, stereo and sound close for > 50 % of 1 s, plus
  // the 200 ms delay and 300 ms confirmation: by 6.0 s.
  EXPECT_LE(*associated, 6.0) << r.log;
  EXPECT_GE(share_on(r, "mr_a", *associated, 10.2), 0.9) << r.log;
  EXPECT_FALSE(first_time_on(r, "mr_b", 0.0).value_or(99.0) < 10.0) << r.log;
}

// t6: B's new sound from out of sight takes the focus, by the priority rule, within a second of
// B's first word (200 ms delay, stream confirmation, 300 ms of confirmation as a challenger).
TEST(AttentionPaper2, TurnsToBsNewSoundAtT6) {
  const auto& r = closed_loop_run();
  const auto b = first_time_on(r, "mr_b", 10.0);
  ASSERT_TRUE(b.has_value()) << r.log;
  EXPECT_LE(*b, 11.0) << r.log;
  bool by_priority = false;
  for (const auto& t : r.ticks)
    if (t.d.changed && t.t_s >= 10.0 && t.t_s <= *b + 1e-9 && attended(t) == "mr_b")
      by_priority = by_priority || t.d.rule == MC::RULE_PRIORITY;
  EXPECT_TRUE(by_priority) << r.log;
}

// t7-t10: SIG looks at B from then on: the focus on B on at least 90 % of the ticks from 1 s after
// the turn began to the end (through B's pause, step 2 keeps B's association), the body within
// 10 deg of B at the end (the deadband is 2 deg, the plant settles in ~1.5 s), and B is attended as
// an associated stream once B speaks again after the pause (15.0 s) - by 18.0 s.
TEST(AttentionPaper2, KeepsBAfterwards) {
  const auto& r = closed_loop_run();
  const auto b = first_time_on(r, "mr_b", 10.0);
  ASSERT_TRUE(b.has_value()) << r.log;
  EXPECT_GE(share_on(r, "mr_b", *b + 1.0, 20.0), 0.9) << r.log;
  const auto& last = r.ticks.back();
  double b_az = 0.0;
  for (const auto& p : last.people)
    if (p.name == "mr_b") b_az = p.world_azimuth_deg;
  EXPECT_LE(std::abs(geometry::angle_diff_deg(last.body_yaw_deg, b_az)), 10.0) << r.log;
  bool associated = false;
  for (const auto& t : r.ticks)
    if (t.t_s <= 18.0 && t.t_s > 12.0 && attended(t) == "mr_b")
      associated = associated || t.d.focus_class == MC::FOCUS_ASSOCIATED;
  EXPECT_TRUE(associated) << r.log;
}

// No flicker: the attended person changes exactly twice (nobody -> A, A -> B), however often
// association re-forms the streams in between.
TEST(AttentionPaper2, ThePersonAttendedChangesTwice) {
  const auto& r = closed_loop_run();
  std::vector<std::string> people;
  for (const auto& t : r.ticks) {
    const auto who = attended(t);
    if (who.empty()) continue;
    if (people.empty() || people.back() != who) people.push_back(who);
  }
  EXPECT_EQ(people, (std::vector<std::string>{"mr_a", "mr_b"})) << r.log;
}

}  // namespace
}  // namespace sigtrack

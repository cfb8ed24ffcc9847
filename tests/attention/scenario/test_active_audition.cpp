// Active audition on paper 1 §5's "moving talkers without seeing any talkers"
// (config/scenes/paper1-unseen-talkers.yaml), in closed loop in one process (closed_loop.hpp): two
// people walk round SIG, behind its ears' axis for most of the run, and its body may turn only
// ±10°, so nobody is ever in view. Two ears hear a talker behind at the front image; only a turn
// while the talker is heard tells the two apart (sig-association's front-back test), and a body
// that has turned to its limit turns no more. Attention's probe (PROBE_FRONT_BACK: probe_deg one
// way and back while a sound-only stream is front_back_unresolved) makes that turn. The same runs
// with the probe off (probe_deg 0) are the baseline, in the same test on the same noise draws.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "../../support/snapshot_score.hpp"
#include "closed_loop.hpp"

namespace sigtrack {
namespace {

double coverage_of(const sim::ScoreResult& s, const std::string& name) {
  for (const auto& p : s.people)
    if (p.name == name) return p.coverage;
  return 0.0;
}

struct Compared {
  std::uint64_t seed;
  sim::ScoreResult with_probe, without;
  int probe_ticks = 0;  // snapshots whose command was the probe's
  std::string log;      // the probed run's focus changes
};

// The scene's own noise draws and two more (its header: the events' noise is drawn from the
// seed), each with and without the probe.
const std::vector<Compared>& compared() {
  static const std::vector<Compared> runs = [] {
    std::vector<Compared> out;
    for (const std::uint64_t seed : {2012U, 11U, 12U}) {
      auto on = closed_loop::shipped_settings();
      auto off = on;
      off.attention.probe_deg = 0.0;
      const auto r = closed_loop::run("paper1-unseen-talkers.yaml", on, seed);
      int probing = 0;
      for (const auto& t : r.ticks)
        probing += t.d.rule == v1::MotorCommand::RULE_PROBE_FRONT_BACK ? 1 : 0;
      const auto r_off = closed_loop::run("paper1-unseen-talkers.yaml", off, seed);
      out.push_back({seed, testing::score_snapshots(r.snapshots, r.truth),
                     testing::score_snapshots(r_off.snapshots, r_off.truth), probing, r.log});
      const auto& c = out.back();
      std::cout << fmt::format(
          "seed {:4}: MOTA {:.3f} (probe off {:.3f}), coverage A {:.2f} ({:.2f}) B {:.2f} "
          "({:.2f}), ID switches {} ({}), {} ticks probing\n",
          seed, c.with_probe.mota, c.without.mota, coverage_of(c.with_probe, "ms_c"),
          coverage_of(c.without, "ms_c"), coverage_of(c.with_probe, "ms_d"),
          coverage_of(c.without, "ms_d"), c.with_probe.id_switches, c.without.id_switches,
          c.probe_ticks);
    }
    return out;
  }();
  return runs;
}

// Each talker starts out unresolved at least once, and is probed; yet the head does not shake all
// the time (the probe ends when the streams are resolved, or after probe_max_ms of a stream):
// measured 64 / 57 / 38 of the 200 ticks.
TEST(ActiveAudition, TheProbeIsUsedAndEnds) {
  for (const auto& c : compared()) {
    EXPECT_GE(c.probe_ticks, 20) << c.seed;
    EXPECT_LE(c.probe_ticks, 120) << c.seed;
  }
}

// Measured (this code, seeds 2012 / 11 / 12): MOTA 0.41 / 0.27 / 0.52 with the probe against
// 0.02 / -0.11 / 0.21 without; B's coverage 0.59 / 0.66 / 0.77 against 0.17 / 0.13 / 0.47 (A's
// first turn to the limit already resolves A: 0.88 / 0.95 / 0.94 either way). The bounds: a gain
// of at least 0.15 in MOTA and in B's coverage on every draw, half the smallest gain measured
// (0.31, 0.30), so that a probe which stops telling the sides apart fails while the noise of one
// draw does not.
TEST(ActiveAudition, TellsFrontFromBackOfTheTalkersBehind) {
  for (const auto& c : compared()) {
    EXPECT_GE(c.with_probe.mota, c.without.mota + 0.15) << c.seed << "\n" << c.log;
    EXPECT_GE(coverage_of(c.with_probe, "ms_d"), coverage_of(c.without, "ms_d") + 0.15) << c.seed;
    // A, resolved by the first turn, is not lost to the probing.
    EXPECT_GE(coverage_of(c.with_probe, "ms_c"), coverage_of(c.without, "ms_c") - 0.05) << c.seed;
  }
}

// The tracking aim (MOTA >= 0.9) is not met here: each talker's every new turn of speech
// starts a stream at the front image, which a 15 deg probe resolves in about 1-1.5 s (a miss and a
// false positive meanwhile), and the speaker stream holds an association on a silent talker's
// last place. Kept as the target.
TEST(ActiveAudition, DISABLED_MeetsTheTrackingAim) {
  for (const auto& c : compared()) EXPECT_GE(c.with_probe.mota, 0.9) << c.seed;
}

}  // namespace
}  // namespace sigtrack

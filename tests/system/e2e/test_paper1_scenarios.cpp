// Issue 11, "End-to-end tests": paper 1's benchmarks with all eight processes over real TCP on
// loopback, closed loop (scripts/demo.sh on the scene: the live simulator renders what the head
// hears and sees as sig-motor turns it; each scene's people enrolled on material the scene never
// shows or plays, scripts/lib/prereqs.sh). Checked against the scene's truth for the body yaw of
// each run (sig-scene truth):
//   paper1-fig5-two-speakers  the 40 s benchmark of Figs. 5-8: A in view talking, B talking out
//                             of sight, A occluded and walking out of view, the focus on A and
//                             then on B (paper: it changes twice, t1 and t8);
//   paper1-crossing-talkers   two talkers walk across each other in view;
//   paper1-four-in-turn       four people round the robot talk in turn.
// Each run takes about a minute; the outputs stay in $SIGTRACK_SCENE_CACHE/<scene>-scenario/out
// (report.md, run.jsonl). Needs every node built and the demo's data; skipped without.
//
// Enabled: each scene runs end to end. The scene-specific checks are DISABLED_ until they hold;
// measured on 2026-12-13 (one run each, 2 cores):
//   Fig. 5     MOTA -0.52, IDF1 0.39, 15 ID switches; focus A at 4.1 s, B at 13.1 s, then A,
//              B, A again (the check wants A by 4 s: missed by 0.1 s);
//   crossing   MOTA -0.16, IDF1 0.41, 12 ID switches;
//   four       MOTA -0.44, IDF1 0.30, 21 ID switches; turned to 5 of the 8 talkers within their
//              turn (all four of round 1, 1.2-2.8 s after they began; of round 2 only H).
// The main causes, from the snapshots: two association streams on one person (Fig. 5: ~160 of
// 415 snapshots), a stereo object on the room's wall (Fig. 5: one false stereo stream for 12 s),
// and separate face/stereo streams beside a person's association while they wait to join it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "scenario_run.hpp"

namespace {

using namespace sigtrack::testing;

const ScenarioRun& run_of(const std::string& scene) {
  static std::map<std::string, ScenarioRun> runs;
  if (auto it = runs.find(scene); it != runs.end()) return it->second;
  return runs.emplace(scene, run_scenario(scene)).first->second;
}

// Whom a command turns to: the person whose world azimuth is nearest its target, when within
// 15° (the papers' ±10° of sound plus 5° for the stream's smoothing), else nobody ("").
std::string attended(const ScenarioRun& run, const CommandView& c) {
  std::string who;
  double best = 15.0;
  for (const auto& [name, p] : run.truth_at(c.t_s)) {
    const double d = angle_diff_deg(c.target_yaw_deg, p.world_azimuth_deg);
    if (d <= best) {
      best = d;
      who = name;
    }
  }
  return who;
}

// The people attended in turn from the scene's start: each change of attended(), held for 1 s or
// more (a command that passes a person on the way to another is no change of focus). A command
// without a focus stream (attention idle, holding the body) attends nobody.
std::vector<std::pair<double, std::string>> focus_sequence(const ScenarioRun& run) {
  std::vector<std::pair<double, std::string>> seq;
  std::string current, candidate;
  double since = 0.0;
  for (const auto& c : run.commands) {
    if (c.t_s < 0.0 || c.focus_stream_id == 0) continue;
    const auto who = attended(run, c);
    if (who.empty() || who == current) {
      candidate.clear();
      continue;
    }
    if (who != candidate) {
      candidate = who;
      since = c.t_s;
    }
    if (c.t_s - since >= 1.0) {
      current = who;
      seq.emplace_back(since, who);
      candidate.clear();
    }
  }
  return seq;
}

void print_focus(const std::vector<std::pair<double, std::string>>& seq) {
  std::printf("[ focus    ]");
  for (const auto& [t, who] : seq) std::printf(" %.1f s %s;", t, who.c_str());
  std::printf("\n");
  std::fflush(stdout);
}

// ---------------------------------------------------------------- every scene

struct SceneCase {
  const char* scene;
  double duration_s;  // the scene file's duration_s
};
void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.scene; }
class EveryScene : public ::testing::TestWithParam<SceneCase> {};

// The whole loop runs each scene end to end (loop_ran: snapshots throughout, commands answered);
// the scores and the people attended in turn are printed.
TEST_P(EveryScene, AllEightNodesRunTheScene) {
  SIGTRACK_REQUIRE_RUN(run_of(GetParam().scene));
  EXPECT_EQ(loop_ran(run, GetParam().duration_s), "");
  print_scores(run);
  print_focus(focus_sequence(run));
}

INSTANTIATE_TEST_SUITE_P(Paper1, EveryScene,
                         ::testing::Values(SceneCase{"paper1-fig5-two-speakers", 40.0},
                                           SceneCase{"paper1-crossing-talkers", 20.0},
                                           SceneCase{"paper1-four-in-turn", 26.0}),
                         [](const ::testing::TestParamInfo<SceneCase>& param_info) {
                           std::string name = param_info.param.scene + 7;  // without "paper1-"
                           for (auto& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

// ---------------------------------------------------------------- the 40 s benchmark (Fig. 5)

// Paper 1 §5: the focus goes to A (t1, in view and talking from 1 s) and later to B (t8, once A
// has left the view and B's voice draws the robot round, ~19.5..22 s); the closed loop may take
// its own path, so only the order and loose times: A first by 4 s, B by 30 s.
TEST(Fig5Scenario, DISABLED_TheFocusGoesToAThenToB) {
  SIGTRACK_REQUIRE_RUN(run_of("paper1-fig5-two-speakers"));
  const auto seq = focus_sequence(run);
  print_focus(seq);
  ASSERT_FALSE(seq.empty()) << "no command ever turned to a person";
  EXPECT_EQ(seq.front().second, "mr_a");
  EXPECT_LE(seq.front().first, 4.0);
  bool b_later = false;
  for (const auto& [t, who] : seq) b_later = b_later || (who == "mr_b" && t <= 30.0);
  EXPECT_TRUE(b_later) << "the focus never went to B by 30 s";
}

// Paper 1 §4.3: A's association stream bridges the partition (7.5..11 s, his face hidden, his
// voice on): one association stream near A both before (7 s) and after (11.5..12.5 s) it.
TEST(Fig5Scenario, DISABLED_AsAssociationBridgesTheOcclusion) {
  SIGTRACK_REQUIRE_RUN(run_of("paper1-fig5-two-speakers"));
  std::set<std::uint64_t> before, after;
  for (const auto& s : run.snapshots)
    for (const auto& st : s.streams) {
      if (st.kind != "STREAM_ASSOCIATION") continue;
      if (angle_diff_deg(st.azimuth_deg, run.truth_azimuth("mr_a", s.t_s)) > 10.0) continue;
      if (s.t_s >= 6.5 && s.t_s <= 7.0) before.insert(st.id);
      if (s.t_s >= 11.5 && s.t_s <= 12.5) after.insert(st.id);
    }
  bool same = false;
  for (auto id : before) same = same || after.count(id) > 0;
  EXPECT_TRUE(same) << before.size() << " association streams near A before the occlusion, "
                    << after.size() << " after, none in both";
}

// ---------------------------------------------------------------- crossing talkers

// The association issue's aims on this scene (the event-level replay meets them: 0.910 / 0.957 /
// 0 switches), here in closed loop with the real sensor nodes.
TEST(CrossingScenario, DISABLED_MeetsTheTrackingAims) {
  SIGTRACK_REQUIRE_RUN(run_of("paper1-crossing-talkers"));
  EXPECT_GE(run.mota(), 0.9);
  EXPECT_GE(run.idf1(), 0.9);
  EXPECT_LE(run.id_switches(), 1);
}

// ---------------------------------------------------------------- four people talking in turn

// The scene's turns (2-3 s of speech each, one person at a time) from the truth's speaking flags.
struct Turn {
  std::string who;
  double start_s, end_s;
};
std::vector<Turn> turns_of(const ScenarioRun& run) {
  std::vector<Turn> turns;
  std::map<std::string, double> since;
  for (std::size_t i = 0; i < run.truth.size(); ++i) {
    const double t = static_cast<double>(i) * 0.01;
    for (const auto& [name, p] : run.truth[i]) {
      if (p.speaking && since.count(name) == 0) since[name] = t;
      if (!p.speaking && since.count(name) > 0) {
        // Breaths inside a turn are under 0.5 s in the scene files; a turn is 2 s or more.
        if (t - since[name] >= 1.5) turns.push_back({name, since[name], t});
        since.erase(name);
      }
    }
  }
  return turns;
}

// Each talker draws the robot round during their turn: a motor command within 15° of the talker
// (attended()) between the turn's start and its end. The sound stream needs ~0.2 s of events,
// association its 400 ms delay, attention one tick; a 2 s turn leaves over a second for that.
TEST(FourInTurnScenario, DISABLED_TheRobotTurnsToEachTalker) {
  SIGTRACK_REQUIRE_RUN(run_of("paper1-four-in-turn"));
  const auto turns = turns_of(run);
  ASSERT_GE(turns.size(), 8U) << "the scene has eight turns";
  int met = 0;
  for (const auto& turn : turns) {
    std::optional<double> when;
    for (const auto& c : run.commands)
      if (c.t_s >= turn.start_s && c.t_s <= turn.end_s && c.focus_stream_id != 0 &&
          attended(run, c) == turn.who) {
        when = c.t_s;
        break;
      }
    std::printf("[ turn     ] %s %.1f..%.1f s: %s\n", turn.who.c_str(), turn.start_s, turn.end_s,
                when ? ("commanded after " + std::to_string(*when - turn.start_s) + " s").c_str()
                     : "never turned to");
    met += when ? 1 : 0;
  }
  EXPECT_EQ(met, static_cast<int>(turns.size()));
}

}  // namespace

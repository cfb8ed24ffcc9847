// Replay of the paper scenarios' event-level logs (sim/events with config/sim-events.yaml: sound
// directions with a 5° sigma, i.e. ~95 % within the papers' ±10°, voices split into a second
// harmonic group in half their frames as sig-sound does, misses and false alarms on every sensor)
// through the engine; the snapshots are scored against the scene truth with the project's scorer
// (CLEAR MOT, IDF1) with a 10° gate.
//
// The aim is MOTA >= 0.9, IDF1 >= 0.9 and at most one ID switch per scene (met on the four
// scenes); every scene also has a test of the bound measured today (a regression guard; the
// figures are printed either way).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <map>

#include "../../support/scene_cache.hpp"
#include "../support/replay.hpp"

namespace sigtrack::association {
namespace {

namespace fs = std::filesystem;

fs::path source_dir() {
  const char* s = std::getenv("SIGTRACK_SOURCE_DIR");
  if (s == nullptr) throw std::runtime_error("SIGTRACK_SOURCE_DIR is not set (run through ctest)");
  return s;
}

// Each scene is rendered (cached) and replayed once per test program.
const sim::ScoreResult& scene_score(const std::string& scene) {
  static std::map<std::string, sim::ScoreResult> cache;
  if (auto it = cache.find(scene); it != cache.end()) return it->second;
  const auto render = sigtrack::testing::SceneCache::from_env().render(
      {source_dir() / "config/scenes" / (scene + ".yaml"), std::nullopt, {"--skip-video"}});
  const auto truth = sim::read_truth_jsonl(render.dir / "truth.jsonl");
  const auto snapshots = testing::replay_log(render.dir / "events.siglog");
  const auto r = testing::score_snapshots(snapshots, truth);
  std::cout << "[ scene    ] " << scene << ": " << sim::score_summary_line(r) << "\n"
            << sim::score_to_table(r) << std::flush;
  return cache.emplace(scene, r).first->second;
}

struct Bound {
  const char* scene;
  double mota;  // measured today minus a margin for platform differences in the last digits
  double idf1;
  std::uint64_t id_switches;
};

// Measured on this code (see association/README.md, "Replay scores"): young streams published
// as joining the person they are next to, sound tracks followed across the side line (±90°),
// re-identification by face, speaker, or place and voice, a dormant stream not matched by its
// mirror, a speaker stream not sure of its name taking its runner-up, a sound stream confirmed
// taking the tentative streams of its voice beside it, a sound line's slope with the walker's
// speed prior, a dormant speaker stream woken only by its best name, a new voice taking the id
// of somebody never heard by place. Bounds are the measured
// figures less 0.02 (MOTA, IDF1) for platform differences in the last digits of the noise draws and
// fits.
const Bound kMeasured[] = {
    {"paper2-two-speakers", 0.91, 0.94, 0},       // measured 0.932 / 0.966 / 0
    {"paper1-fig5-two-speakers", 0.94, 0.96, 0},  // measured 0.967 / 0.983 / 0
    {"paper1-crossing-talkers", 0.97, 0.97, 0},   // measured 0.995 / 0.997 / 0
    {"paper1-four-in-turn", 0.90, 0.94, 0},       // measured 0.930 / 0.964 / 0
};

class Replay : public ::testing::TestWithParam<Bound> {};

TEST_P(Replay, HoldsTheMeasuredBound) {
  const Bound b = GetParam();
  const auto& r = scene_score(b.scene);
  EXPECT_GE(r.mota, b.mota);
  EXPECT_GE(r.idf1, b.idf1);
  EXPECT_LE(r.id_switches, b.id_switches);
  // Every counted person is tracked most of the time, within the gate.
  for (const auto& p : r.people) EXPECT_GE(p.coverage, 0.8) << p.name;
}

void expect_aim(const sim::ScoreResult& r) {
  EXPECT_GE(r.mota, 0.9);
  EXPECT_GE(r.idf1, 0.9);
  EXPECT_LE(r.id_switches, 1U);
}

// The aim, met on the four scenes.
TEST(ReplayAim, CrossingTalkersMeetsTheAim) { expect_aim(scene_score("paper1-crossing-talkers")); }
TEST(ReplayAim, Paper2TwoSpeakersMeetsTheAim) { expect_aim(scene_score("paper2-two-speakers")); }
TEST(ReplayAim, Paper1Fig5TwoSpeakersMeetsTheAim) {
  expect_aim(scene_score("paper1-fig5-two-speakers"));
}

// Paper 1 §5's "alternative talking of four speakers" (our numbers: the paper gives none): each
// talker silent and out of sight for 6-9 s between their turns. Met on this draw since a confirmed
// sound stream takes the tentative streams of its voice beside it (absorb_tentative_duplicates):
// before, E's first events started two streams 13° apart that split them, the one confirmed first
// sat 12° off her and the other became a second track for 0.4 s (0.917 / 0.950 / 2 switches).
// Not met on two of seven other noise draws (sig-scene render --seed 11..17: 2, 0, 4, 0, 0, 0 and
// 0 switches; association/README.md, "Replay scores", has the figures).
TEST(ReplayAim, Paper1FourInTurnMeetsTheAim) { expect_aim(scene_score("paper1-four-in-turn")); }

INSTANTIATE_TEST_SUITE_P(Scenes, Replay, ::testing::ValuesIn(kMeasured), [](const auto& p) {
  std::string n = p.param.scene;
  for (auto& c : n)
    if (c == '-') c = '_';
  return n;
});

}  // namespace
}  // namespace sigtrack::association

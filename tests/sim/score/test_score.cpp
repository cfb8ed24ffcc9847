// The scorer on hand-made cases; every expected value is computed by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "sigtrack/sim/score.hpp"

namespace sigtrack::sim {
namespace {

// Exact sums of a few small decimals: only floating-point rounding separates them.
constexpr double kEps = 1e-9;

GroundTruthObject person(const std::string& name, double az, bool counts = true) {
  return GroundTruthObject{name, az, counts};
}
Hypothesis hyp(std::uint64_t id, double az) { return Hypothesis{id, az}; }

ScoreFrame frame(double t, std::vector<GroundTruthObject> truth, std::vector<Hypothesis> h) {
  return ScoreFrame{t, std::move(truth), std::move(h)};
}

const PersonScore& of(const ScoreResult& r, const std::string& name) {
  for (const auto& p : r.people)
    if (p.name == name) return p;
  throw std::runtime_error("no person " + name);
}

TEST(ScoreAzimuth, DistanceWrapsAround) {
  EXPECT_NEAR(azimuth_distance_deg(179, -179), 2.0, kEps);
  EXPECT_NEAR(azimuth_difference_deg(-179, 179), 2.0, kEps);   // -358 wrapped
  EXPECT_NEAR(azimuth_difference_deg(179, -179), -2.0, kEps);  // +358 wrapped
  EXPECT_NEAR(azimuth_distance_deg(10, 370), 0.0, kEps);
  EXPECT_NEAR(azimuth_distance_deg(0, 180), 180.0, kEps);
}

TEST(ScoreAssignment, HungarianBeatsGreedy) {
  // Greedy takes the -5 first, leaving 0: total -5. Optimal: row 0 → col 1, row 1 → col 0: -8.
  const auto a = min_cost_assignment({{-5, -4}, {-4, 0}});
  EXPECT_EQ(a, (std::vector<int>{1, 0}));
  // More rows than columns: the row left out gets -1; 1 + 2 = 3 is the cheapest pairing.
  const auto b = min_cost_assignment({{1}, {5}, {7}});
  EXPECT_EQ(b, (std::vector<int>{0, -1, -1}));
  const auto c = min_cost_assignment({{9, 1, 9}, {2, 9, 9}});
  EXPECT_EQ(c, (std::vector<int>{1, 0}));
}

TEST(Score, PerfectTracking) {
  // A at 0° followed by id 1 at 1°, B at 90° by id 2 at 88°, 10 frames.
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 10; ++i)
    frames.push_back(frame(i * 0.01, {person("A", 0), person("B", 90)}, {hyp(1, 1), hyp(2, 88)}));
  const auto r = score(frames);
  EXPECT_EQ(r.ground_truth, 20u);
  EXPECT_EQ(r.matches, 20u);
  EXPECT_EQ(r.misses + r.false_positives + r.id_switches, 0u);
  EXPECT_NEAR(r.mota, 1.0, kEps);
  EXPECT_NEAR(r.motp_deg, 1.5, kEps);  // errors 1° and 2°, equally often
  EXPECT_NEAR(r.idf1, 1.0, kEps);
  EXPECT_NEAR(r.azimuth_error.mean_signed_deg, -0.5, kEps);  // (+1 - 2) / 2
  EXPECT_NEAR(r.azimuth_error.max_abs_deg, 2.0, kEps);
  EXPECT_NEAR(r.azimuth_error.rms_deg, std::sqrt(2.5), kEps);  // sqrt((1 + 4) / 2)
  EXPECT_NEAR(of(r, "A").coverage, 1.0, kEps);
  EXPECT_NEAR(of(r, "B").mean_abs_error_deg, 2.0, kEps);
  EXPECT_EQ(of(r, "B").idf1_hypothesis, 2u);
  EXPECT_EQ(r.false_events, 0u);
}

TEST(Score, OneMiss) {
  // A at 0° for 4 frames, id 1 absent in frame 2 and back afterwards (same id: no switch).
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 4; ++i)
    frames.push_back(frame(i * 0.01, {person("A", 0)},
                           i == 2 ? std::vector<Hypothesis>{} : std::vector{hyp(1, 0)}));
  const auto r = score(frames);
  EXPECT_EQ(r.misses, 1u);
  EXPECT_EQ(r.id_switches, 0u);
  EXPECT_NEAR(r.mota, 0.75, kEps);  // 1 - 1/4
  // IDTP 3, IDFN 1, IDFP 0: 6 / (6 + 1).
  EXPECT_NEAR(r.idf1, 6.0 / 7.0, kEps);
  EXPECT_NEAR(r.idr, 0.75, kEps);
  EXPECT_NEAR(r.idp, 1.0, kEps);
  EXPECT_NEAR(of(r, "A").coverage, 0.75, kEps);
}

TEST(Score, OneFalsePositive) {
  // A at 0° tracked by id 1 for 4 frames; id 2 at 50° (nobody there) in frame 1 only.
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 4; ++i) {
    std::vector h{hyp(1, 0)};
    if (i == 1) h.push_back(hyp(2, 50));
    frames.push_back(frame(i, {person("A", 0)}, h));
  }
  ScoreOptions o;
  o.frame_step_s = 1.0;  // 4 frames = 4 s
  const auto r = score(frames, o);
  EXPECT_EQ(r.false_positives, 1u);
  EXPECT_NEAR(r.mota, 0.75, kEps);  // 1 - 1/4
  // IDTP 4, IDFP 1, IDFN 0: 8 / 9.
  EXPECT_NEAR(r.idf1, 8.0 / 9.0, kEps);
  EXPECT_EQ(r.false_events, 1u);
  EXPECT_NEAR(r.false_events_per_minute, 15.0, kEps);  // 1 event in 4 s
}

TEST(Score, FalseEventsCountRunsNotFrames) {
  // id 2 points where nobody is in frames 0-2, is absent in 3, and again in 4-5: two events
  // (two runs), five false-positive frames.
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 6; ++i) {
    std::vector<Hypothesis> h;
    if (i != 3) h.push_back(hyp(2, -90));
    frames.push_back(frame(i, {person("A", 0, false)}, h));
  }
  ScoreOptions o;
  o.frame_step_s = 10.0;  // 60 s in all
  const auto r = score(frames, o);
  EXPECT_EQ(r.false_positives, 5u);
  EXPECT_EQ(r.false_events, 2u);
  EXPECT_NEAR(r.false_events_per_minute, 2.0, kEps);
  EXPECT_TRUE(std::isnan(r.mota));  // nobody counted: undefined, not 1 or 0
}

TEST(Score, IdSwitchCountedOnceInMotaButIdf1PenalisesTheRest) {
  // A at 0° for 10 frames: id 1 in frames 0-3, id 2 in frames 4-9.
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 10; ++i)
    frames.push_back(frame(i, {person("A", 0)}, {hyp(i < 4 ? 1 : 2, 0)}));
  const auto r = score(frames);
  EXPECT_EQ(r.id_switches, 1u);
  EXPECT_EQ(r.misses + r.false_positives, 0u);
  EXPECT_NEAR(r.mota, 0.9, kEps);  // 1 - 1/10
  // Globally A ↔ 2 (6 frames): IDTP 6, IDFN 4, IDFP 4 (id 1's frames): 12 / 20.
  EXPECT_NEAR(r.idf1, 0.6, kEps);
  EXPECT_EQ(of(r, "A").id_switches, 1u);
  EXPECT_EQ(of(r, "A").idf1_hypothesis, 2u);
  // Where: frame 4 (t 4 s), id 1 to id 2; listed in the JSON and the table too.
  ASSERT_EQ(r.switches.size(), 1u);
  EXPECT_NEAR(r.switches[0].t_s, 4.0, kEps);
  EXPECT_EQ(r.switches[0].person, "A");
  EXPECT_EQ(r.switches[0].from_id, 1u);
  EXPECT_EQ(r.switches[0].to_id, 2u);
  const auto j = nlohmann::json::parse(score_to_json(r));
  ASSERT_EQ(j["switches"].size(), 1u);
  EXPECT_EQ(j["switches"][0]["to_id"], 2);
  EXPECT_NE(score_to_table(r).find("ID switch at 4.00 s: A from id 1 to id 2"), std::string::npos);
}

TEST(Score, KeepsLastCorrespondenceWhileInsideTheGate) {
  // Frame 0: only id 1 at 8°. Frame 1: id 1 still at 8° and id 2 at exactly 0°. CLEAR MOT keeps
  // A ↔ 1 (no switch); id 2 is a false positive. MOTA = 1 - 1/2, MOTP = 8.
  const auto r = score({frame(0, {person("A", 0)}, {hyp(1, 8)}),
                        frame(1, {person("A", 0)}, {hyp(1, 8), hyp(2, 0)})});
  EXPECT_EQ(r.id_switches, 0u);
  EXPECT_EQ(r.false_positives, 1u);
  EXPECT_NEAR(r.mota, 0.5, kEps);
  EXPECT_NEAR(r.motp_deg, 8.0, kEps);
}

TEST(Score, OptimalAssignmentMaximisesMatches) {
  // A at 0°, B at 10°; id 1 at 4°, id 2 at -5°. Distances: A-1 4, A-2 5, B-1 6, B-2 15 (out).
  // Nearest-first would pair A-1 and leave B unmatched; the optimum is A-2 and B-1.
  const auto r = score({frame(0, {person("A", 0), person("B", 10)}, {hyp(1, 4), hyp(2, -5)})});
  EXPECT_EQ(r.matches, 2u);
  EXPECT_EQ(r.misses, 0u);
  EXPECT_NEAR(r.motp_deg, 5.5, kEps);  // (5 + 6) / 2
}

TEST(Score, GateJustInsideAndOutside) {
  const auto inside = score({frame(0, {person("A", 0)}, {hyp(1, 9.99)})});
  EXPECT_EQ(inside.matches, 1u);
  EXPECT_NEAR(inside.mota, 1.0, kEps);
  const auto edge = score({frame(0, {person("A", 20)}, {hyp(1, 30)})});  // exactly 10°: inside
  EXPECT_EQ(edge.matches, 1u);
  const auto outside = score({frame(0, {person("A", 0)}, {hyp(1, -10.01)})});
  EXPECT_EQ(outside.matches, 0u);
  EXPECT_EQ(outside.misses, 1u);
  EXPECT_EQ(outside.false_positives, 1u);
  EXPECT_NEAR(outside.mota, -1.0, kEps);  // 1 - (1 + 1)/1
  EXPECT_NEAR(outside.idf1, 0.0, kEps);
  // A wider gate takes it.
  ScoreOptions wide;
  wide.gate_deg = 15;
  EXPECT_EQ(score({frame(0, {person("A", 0)}, {hyp(1, -10.01)})}, wide).matches, 1u);
}

TEST(Score, AzimuthWrapAround) {
  // Truth at 179°, hypothesis at -179°: 2° apart (not 358°).
  const auto r = score({frame(0, {person("A", 179)}, {hyp(1, -179)})});
  EXPECT_EQ(r.matches, 1u);
  EXPECT_NEAR(r.motp_deg, 2.0, kEps);
  EXPECT_NEAR(r.azimuth_error.mean_signed_deg, 2.0, kEps);  // counter-clockwise of the truth
}

TEST(Score, PersonNotCountedIsNeitherMissNorFalsePositive) {
  // Frame 0: A counts, id 1 on her. Frame 1: A neither speaks nor is seen, id 1 still on her
  // (don't care). Frame 2: A does not count and nobody points at her (no miss).
  const auto r = score({frame(0, {person("A", 0)}, {hyp(1, 0)}),
                        frame(1, {person("A", 0, false)}, {hyp(1, 0)}),
                        frame(2, {person("A", 0, false)}, {})});
  EXPECT_EQ(r.ground_truth, 1u);
  EXPECT_EQ(r.matches, 1u);
  EXPECT_EQ(r.misses, 0u);
  EXPECT_EQ(r.false_positives, 0u);
  EXPECT_EQ(r.ignored, 1u);
  EXPECT_NEAR(r.mota, 1.0, kEps);
  EXPECT_NEAR(r.idf1, 1.0, kEps);  // the ignored frame is no IDFP either
  EXPECT_EQ(of(r, "A").counted_frames, 1u);
  EXPECT_NEAR(of(r, "A").coverage, 1.0, kEps);
  // A hypothesis far from the uncounted person is a false positive all the same.
  const auto far = score({frame(0, {person("A", 0, false)}, {hyp(1, 45)})});
  EXPECT_EQ(far.false_positives, 1u);
}

TEST(Score, Idf1TwoTracksSwappingHalfway) {
  // A at 0°, B at 60°, 10 frames. Id 1 is on A in frames 0-4 and on B in 5-9; id 2 the reverse.
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 10; ++i) {
    const bool first = i < 5;
    frames.push_back(frame(i, {person("A", 0), person("B", 60)},
                           {hyp(1, first ? 0 : 60), hyp(2, first ? 60 : 0)}));
  }
  const auto r = score(frames);
  // Frame 5: both old pairs are out of the gate, both people re-matched: 2 switches of 20.
  EXPECT_EQ(r.id_switches, 2u);
  ASSERT_EQ(r.switches.size(), 2u);
  EXPECT_NEAR(r.switches[0].t_s, 5.0, kEps);
  EXPECT_NEAR(r.switches[1].t_s, 5.0, kEps);
  EXPECT_NE(r.switches[0].person, r.switches[1].person);
  EXPECT_NEAR(r.mota, 0.9, kEps);
  // Every pairing holds 5 frames: IDTP 10 of 20 truth and 20 hypothesis frames: 20 / 40.
  EXPECT_NEAR(r.idf1, 0.5, kEps);
}

TEST(Score, Idf1PicksTheBestGlobalAssignment) {
  // As above but the swap comes after 7 frames: A-1 and B-2 hold 7 frames each, A-2 and B-1 3.
  // IDTP 14, IDFP = IDFN = 6: 28 / 40.
  std::vector<ScoreFrame> frames;
  for (int i = 0; i < 10; ++i) {
    const bool first = i < 7;
    frames.push_back(frame(i, {person("A", 0), person("B", 60)},
                           {hyp(1, first ? 0 : 60), hyp(2, first ? 60 : 0)}));
  }
  const auto r = score(frames);
  EXPECT_EQ(r.idtp, 14u);
  EXPECT_NEAR(r.idf1, 0.7, kEps);
  EXPECT_EQ(of(r, "A").idf1_hypothesis, 1u);
  EXPECT_EQ(of(r, "B").idf1_hypothesis, 2u);
}

TEST(Score, JsonAndTableCarryTheNumbers) {
  const auto r = score({frame(0, {person("A", 0)}, {hyp(1, 4)}), frame(1, {person("A", 0)}, {})});
  const auto j = nlohmann::json::parse(score_to_json(r));
  EXPECT_NEAR(j["clear_mot"]["mota"].get<double>(), 0.5, kEps);  // 1 - 1/2
  EXPECT_NEAR(j["clear_mot"]["motp_deg"].get<double>(), 4.0, kEps);
  EXPECT_EQ(j["people"][0]["name"], "A");
  EXPECT_NEAR(j["people"][0]["coverage"].get<double>(), 0.5, kEps);
  // No false events in 2 × 10 ms, and NaN fields print as null.
  EXPECT_EQ(j["false_events"].get<int>(), 0);
  EXPECT_TRUE(nlohmann::json::parse(score_to_json(score({})))["clear_mot"]["mota"].is_null());
  const auto table = score_to_table(r);
  EXPECT_NE(table.find("MOTA"), std::string::npos);
  EXPECT_NE(table.find("0.500"), std::string::npos);
  EXPECT_NE(score_summary_line(r).find("mota=0.500000"), std::string::npos);
}

}  // namespace
}  // namespace sigtrack::sim

// Paper 1's bundled scenes do what the papers describe, read from their ground truth: the Fig. 5
// scenario's occlusion, out-of-sight spell, two speakers apart then close, the turning body; two
// talkers whose azimuth order swaps; talkers never in view; four speakers in turn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "../scene/bundled_scenes.hpp"
#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::sim {
namespace {

struct Loaded {
  Scene scene;
  std::vector<TruthFrame> truth;
};

Loaded load_bundled(const std::string& name) {
  Loaded l;
  l.scene = load_scene(testing::bundled_scene_path(name));
  l.truth = compute_truth(l.scene);
  return l;
}

std::size_t index_of(const Scene& s, const std::string& name) {
  for (std::size_t i = 0; i < s.people.size(); ++i)
    if (s.people[i].name == name) return i;
  ADD_FAILURE() << "no person " << name;
  return 0;
}

struct Span {
  double start_s = 0.0;
  double end_s = 0.0;  // the first frame after the run (or the last frame)
  double length_s() const { return end_s - start_s; }
};

// Maximal runs of consecutive truth frames for which `pred` holds.
std::vector<Span> runs(const std::vector<TruthFrame>& truth,
                       const std::function<bool(const TruthFrame&)>& pred) {
  std::vector<Span> out;
  bool in = false;
  for (const auto& f : truth) {
    if (pred(f) && !in) {
      out.push_back({f.t_s, f.t_s});
      in = true;
    } else if (!pred(f) && in) {
      out.back().end_s = f.t_s;
      in = false;
    }
  }
  if (in) out.back().end_s = truth.back().t_s;
  return out;
}

double fraction(const std::vector<TruthFrame>& truth, double from_s, double to_s,
                const std::function<bool(const TruthFrame&)>& pred) {
  int n = 0, yes = 0;
  for (const auto& f : truth) {
    if (f.t_s < from_s || f.t_s >= to_s) continue;
    ++n;
    yes += pred(f) ? 1 : 0;
  }
  return n > 0 ? static_cast<double>(yes) / n : 0.0;
}

class BundledTruth : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(testing::have_media()) << testing::kMissingMedia; }
};

// Paper 1 §5: "occlusion causes a gap of visual streams between t4 and t5" (t5 = 11 s); "from t6
// to t7, no person can be seen due to the limited range of camera view field"; "up to t = 26 sec,
// two speakers are apart, while in the second half they are close and viewed in the same camera
// view field"; "Mr. A moves and SIG tracks him by rotating its body" from 11 s to 17 s.
TEST_F(BundledTruth, Fig5ScenarioHasItsOcclusionOutOfSightAndCloseSecondHalf) {
  const Loaded loaded = load_bundled("paper1-fig5-two-speakers.yaml");
  const Scene& scene = loaded.scene;
  const std::vector<TruthFrame>& truth = loaded.truth;
  ASSERT_EQ(scene.people.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.duration_s, 40.0);
  const std::size_t a = index_of(scene, "mr_a");
  const std::size_t b = index_of(scene, "mr_b");

  // Occlusion: A within the camera's view but behind an occluder for a while, talking all along
  // (his associated stream carries on by sound), the gap ending at t5 = 11 s (±0.5 s: the paper
  // reads the time off a chart).
  const auto occluded =
      runs(truth, [&](const TruthFrame& f) { return f.people[a].in_view && f.people[a].occluded; });
  ASSERT_FALSE(occluded.empty()) << "A is never occluded in view";
  const Span gap = *std::max_element(occluded.begin(), occluded.end(),
                                     [](auto& x, auto& y) { return x.length_s() < y.length_s(); });
  EXPECT_GE(gap.length_s(), 2.0);
  EXPECT_NEAR(gap.end_s, 11.0, 0.5);
  EXPECT_GT(fraction(truth, gap.start_s, gap.end_s, [&](auto& f) { return f.people[a].speaking; }),
            0.8);

  // Out of sight: a spell of at least a second after the occlusion and in the first half where
  // nobody is in view while somebody talks.
  const auto nobody = runs(truth, [&](const TruthFrame& f) {
    const bool none = std::none_of(f.people.begin(), f.people.end(),
                                   [](const PersonTruth& p) { return p.in_view; });
    const bool talk = std::any_of(f.people.begin(), f.people.end(),
                                  [](const PersonTruth& p) { return p.speaking; });
    return none && talk && f.t_s > gap.end_s && f.t_s < 26.0;
  });
  ASSERT_FALSE(nobody.empty()) << "somebody is always in view";
  EXPECT_GE(std::max_element(nobody.begin(), nobody.end(),
                             [](auto& x, auto& y) { return x.length_s() < y.length_s(); })
                ->length_s(),
            1.0);
  // Before that, A's visual stream is gone for over 3 s while he still talks: the associated
  // stream loses its visual part long enough for attention to move (paper 1 §4.4, rule 3; t6).
  const auto a_unseen_talking = runs(truth, [&](const TruthFrame& f) {
    return !f.people[a].in_view && f.people[a].speaking && f.t_s > gap.end_s && f.t_s < 26.0;
  });
  double longest = 0.0;
  for (const auto& r : a_unseen_talking) longest = std::max(longest, r.length_s());
  EXPECT_GT(longest, 3.0);

  // Two talkers from t3 to 23 s (two auditory streams): both speak most of [4, 23) s.
  EXPECT_GT(fraction(truth, 4.0, 23.0,
                     [&](auto& f) { return f.people[a].speaking && f.people[b].speaking; }),
            0.8);

  // Apart in the first half: never both in view and at least 40° apart (the camera sees 60°)
  // until A walks over at 22 s; close in the second half: both in view, under 30° apart
  // (paper 1's ±10° association gate is far narrower, so they stay two tracks), both talking
  // for part of it (t9..t10).
  for (const auto& f : truth) {
    const double apart = std::abs(
        geometry::angle_diff_deg(f.people[a].world_azimuth_deg, f.people[b].world_azimuth_deg));
    if (f.t_s < 22.0) {
      EXPECT_FALSE(f.people[a].in_view && f.people[b].in_view) << "t " << f.t_s;
      EXPECT_GT(apart, 40.0) << "t " << f.t_s;
    }
    if (f.t_s >= 26.5) {
      EXPECT_TRUE(f.people[a].in_view && f.people[b].in_view) << "t " << f.t_s;
      EXPECT_LT(apart, 30.0) << "t " << f.t_s;
    }
  }
  EXPECT_GT(fraction(truth, 26.0, 40.0,
                     [&](auto& f) { return f.people[a].speaking && f.people[b].speaking; }),
            0.3);

  // The body turns after A from 11 s (the same way as A's azimuth moves) and later to B; over the
  // scenario it sweeps more than 90°.
  const double yaw_11 = body_yaw_at(scene, 11.0), yaw_16 = body_yaw_at(scene, 16.0);
  const double a_11 = truth[1100].people[a].world_azimuth_deg;
  const double a_16 = truth[1600].people[a].world_azimuth_deg;
  EXPECT_GT(std::abs(yaw_16 - yaw_11), 20.0);
  EXPECT_EQ(yaw_16 < yaw_11, a_16 < a_11);
  double lo = 1e9, hi = -1e9;
  for (const auto& f : truth) {
    lo = std::min(lo, f.body_yaw_deg);
    hi = std::max(hi, f.body_yaw_deg);
  }
  EXPECT_GT(hi - lo, 90.0);
}

// Paper 1 §5 "crossing of moving talkers": the two talkers' azimuths cross once, in view and
// while both talk, so their order (who is further left) swaps.
TEST_F(BundledTruth, CrossingTalkersSwapTheirAzimuthOrder) {
  const Loaded loaded = load_bundled("paper1-crossing-talkers.yaml");
  const Scene& scene = loaded.scene;
  const std::vector<TruthFrame>& truth = loaded.truth;
  ASSERT_EQ(scene.people.size(), 2u);
  auto diff = [&](const TruthFrame& f) {
    return geometry::angle_diff_deg(f.people[0].world_azimuth_deg, f.people[1].world_azimuth_deg);
  };
  EXPECT_GT(diff(truth.front()), 30.0);  // A well left of B at the start
  EXPECT_LT(diff(truth.back()), -30.0);  // and well right of B at the end
  int crossings = 0;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    if ((diff(truth[k - 1]) > 0.0) == (diff(truth[k]) > 0.0)) continue;
    ++crossings;
    for (const auto& p : truth[k].people) {
      EXPECT_TRUE(p.speaking) << p.name << " silent at the crossing, t " << truth[k].t_s;
      EXPECT_TRUE(p.in_view) << p.name << " out of view at the crossing, t " << truth[k].t_s;
    }
  }
  EXPECT_EQ(crossings, 1);
  // Both move (the crossing is not one standing and one walking past).
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(std::abs(geometry::angle_diff_deg(truth.back().people[i].world_azimuth_deg,
                                                truth.front().people[i].world_azimuth_deg)),
              30.0)
        << scene.people[i].name;
  }
}

// Paper 1 §5 "moving talkers without seeing any talkers": nobody who talks is ever in the camera's
// view — in the scene's open-loop truth and for any body yaw the robot could turn to.
TEST_F(BundledTruth, UnseenTalkersAreNeverInViewWhileSpeaking) {
  const Loaded loaded = load_bundled("paper1-unseen-talkers.yaml");
  const Scene& scene = loaded.scene;
  const std::vector<TruthFrame>& truth = loaded.truth;
  ASSERT_GE(scene.people.size(), 2u);
  std::vector<int> speaking_frames(scene.people.size(), 0);
  for (const auto& f : truth) {
    for (std::size_t i = 0; i < f.people.size(); ++i) {
      if (!f.people[i].speaking) continue;
      ++speaking_frames[i];
      EXPECT_FALSE(f.people[i].in_view) << f.people[i].name << " at " << f.t_s;
    }
  }
  // Closed loop: whatever yaw the motor chooses within the limits, nobody comes into view (1°
  // steps).
  for (double yaw = scene.robot.yaw_min_deg; yaw <= scene.robot.yaw_max_deg + 1e-9; yaw += 1.0) {
    for (std::size_t k = 0; k < truth.size(); k += 10) {
      for (const auto& p : truth_at(scene, truth[k].t_s, yaw).people)
        EXPECT_FALSE(p.in_view) << p.name << " at " << truth[k].t_s << " s, yaw " << yaw;
    }
  }
  for (std::size_t i = 0; i < scene.people.size(); ++i) {
    EXPECT_GT(speaking_frames[i], 300) << scene.people[i].name << " hardly talks";
    // Moving talkers: each sweeps more than 45° of azimuth.
    double lo = 1e9, hi = -1e9;
    for (const auto& f : truth) {
      // Unwrapped against the start so a talker passing behind (±180°) is not a jump.
      const double az = truth.front().people[i].world_azimuth_deg +
                        geometry::angle_diff_deg(f.people[i].world_azimuth_deg,
                                                 truth.front().people[i].world_azimuth_deg);
      lo = std::min(lo, az);
      hi = std::max(hi, az);
    }
    EXPECT_GT(hi - lo, 45.0) << scene.people[i].name;
  }
}

// Paper 1 §5 "alternative talking of four speakers": at every moment at most one talks, four
// distinct people (with four distinct voices) talk, and consecutive turns change speaker.
TEST_F(BundledTruth, FourPeopleTalkOneAtATime) {
  const Loaded loaded = load_bundled("paper1-four-in-turn.yaml");
  const Scene& scene = loaded.scene;
  const std::vector<TruthFrame>& truth = loaded.truth;
  ASSERT_EQ(scene.people.size(), 4u);
  std::set<std::string> talkers;
  std::vector<std::string> turns;
  for (const auto& f : truth) {
    int n = 0;
    std::string who;
    for (const auto& p : f.people) {
      if (!p.speaking) continue;
      ++n;
      who = p.name;
    }
    EXPECT_LE(n, 1) << "two talk at once at " << f.t_s;
    if (n == 1) {
      talkers.insert(who);
      if (turns.empty() || turns.back() != who) turns.push_back(who);
    }
  }
  EXPECT_EQ(talkers.size(), 4u);
  ASSERT_GE(turns.size(), 4u);
  // The first round has everyone once; silence separates the turns (the turn list changes
  // speaker every time by construction, so check the gaps directly).
  EXPECT_EQ(std::set<std::string>(turns.begin(), turns.begin() + 4).size(), 4u);
  const auto silences = runs(truth, [](const TruthFrame& f) {
    return std::none_of(f.people.begin(), f.people.end(),
                        [](const PersonTruth& p) { return p.speaking; });
  });
  EXPECT_GE(silences.size(), turns.size() - 1);
  std::set<std::filesystem::path> voices;
  for (const auto& p : scene.people) {
    ASSERT_FALSE(p.voice.empty()) << p.name;
    voices.insert(p.voice.front().parent_path());
  }
  EXPECT_EQ(voices.size(), 4u) << "four speakers need four different voices";
}

}  // namespace
}  // namespace sigtrack::sim

// The pipeline on simulated scenes (issue 7, "Accuracy"): people at 1–3 m are found at their
// distance within 5 % and azimuth within 2°, two people 50 cm apart at 2 m are two objects, an arm
// held out moves the torso's position by at most 10 cm, and an empty room gives no objects.
// Truth is the simulator's (sim/truth: horizontal distance and body azimuth of the head point,
// which is also the body's centre line); the parameters are config/stereo.yaml's, for StereoBM
// (the default) and StereoSGBM.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "../support/stereo_scenes.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/stereo_pipeline.hpp"

#ifndef SIGTRACK_CONFIG_DIR
#error "SIGTRACK_CONFIG_DIR must name the source tree's config/"
#endif

namespace sigtrack::stereo {
namespace {

using testing::PersonAt;

// The tolerances: 5 % of the distance, 2° of azimuth.
constexpr double kDistanceTolerance = 0.05;
constexpr double kAzimuthTolerance_deg = 2.0;

StereoConfig load_config(const std::string& algorithm) {
  auto doc = config::load_config_file(std::string(SIGTRACK_CONFIG_DIR) + "/stereo.yaml");
  doc.apply_override("stereo.disparity.algorithm", algorithm);
  return load_stereo_config(doc.root().section("stereo"));
}

struct Outcome {
  cv::Mat truth_disparity_px;  // the renderer's, aligned with the left image
  v1::StereoFrame frame;
  std::vector<LengthwiseObject> objects;
  std::vector<std::string> rejected;
};

Outcome run(const StereoConfig& cfg, const sim::Scene& scene, double yaw_deg = 0.0) {
  const auto faces = sim::FaceImages::load(scene);
  const auto pair = sim::render_stereo_pair(scene, 0.0, yaw_deg, faces);
  StereoPipeline p(cfg, testing::scene_calibration(scene));
  Outcome r;
  r.truth_disparity_px = pair.disparity;
  r.frame = p.process(pair.left, pair.right, 0, 0);
  r.objects = p.objects();
  r.rejected = p.trace().rejected;
  return r;
}

std::string describe(const Outcome& r) {
  std::string s;
  for (const auto& o : r.objects)
    s += fmt::format("  object columns {}..{}: {:.3f} m, {:.2f} deg, {:.2f} m wide\n",
                     o.segment.first_column, o.segment.last_column, o.distance_m, o.azimuth_deg,
                     o.width_m);
  for (const auto& why : r.rejected) s += "  rejected " + why + "\n";
  return s;
}

class StereoScenes : public ::testing::TestWithParam<std::string> {
 protected:
  StereoConfig cfg_ = load_config(GetParam());
};

TEST_P(StereoScenes, OnePersonAt1To3MetresIsWhereTheTruthSays) {
  // Azimuths within ±15°: the columns left of the search range (96 px ≈ the leftmost 8° of the
  // 60° view) have no disparity, so the test keeps the whole body where stereo sees.
  const std::vector<PersonAt> people = {{1.0, 0.0}, {1.0, -12.0}, {1.5, 10.0}, {2.0, -10.0},
                                        {2.0, 3.0}, {2.5, 14.0},  {3.0, 5.0},  {3.0, -15.0}};
  for (std::size_t k = 0; k < people.size(); ++k) {
    const auto scene = testing::make_scene({people[k]}, 100 + k);
    const auto truth = testing::truth_of(scene, 0);
    const auto r = run(cfg_, scene);
    ASSERT_EQ(r.objects.size(), 1U)
        << "person at " << truth.distance_m << " m, " << truth.body_azimuth_deg << " deg\n"
        << describe(r);
    const auto& o = r.objects[0];
    fmt::print("{}: truth {:.3f} m {:6.2f} deg -> {:.3f} m ({:+.2f} %) {:6.2f} deg ({:+.2f})\n",
               GetParam(), truth.distance_m, truth.body_azimuth_deg, o.distance_m,
               100.0 * (o.distance_m / truth.distance_m - 1.0), o.azimuth_deg,
               o.azimuth_deg - truth.body_azimuth_deg);
    EXPECT_NEAR(o.distance_m, truth.distance_m, kDistanceTolerance * truth.distance_m);
    EXPECT_NEAR(o.azimuth_deg, truth.body_azimuth_deg, kAzimuthTolerance_deg);
    // The event carries the same numbers.
    ASSERT_EQ(r.frame.objects_size(), 1);
    EXPECT_DOUBLE_EQ(r.frame.objects(0).distance_m(), o.distance_m);
    EXPECT_DOUBLE_EQ(r.frame.objects(0).azimuth_deg(), o.azimuth_deg);
    // A body is 45 cm wide (sim/video.hpp kBodyWidth_m); the run may gain a few columns of the
    // matcher's fattening at its edges (half a block, 5 px ≈ 2–3 cm at 3 m on each side).
    EXPECT_NEAR(o.width_m, sim::kBodyWidth_m, 0.1);
  }
}

TEST_P(StereoScenes, TwoPeople50cmApartAt2MetresAreTwoObjects) {
  // Side by side 2 m from the head centre at ±asin(0.25 / 2) = ±7.18°: centres 50 cm apart, so
  // the bodies, 45 cm wide, leave a 5 cm gap (14 px at f = 554 px) between them.
  const double half_deg = geometry::rad_to_deg(std::asin(0.25 / 2.0));
  const auto scene =
      testing::make_scene({{2.0, half_deg, false, 1}, {2.0, -half_deg, false, 2}}, 7);
  const auto r = run(cfg_, scene);
  ASSERT_EQ(r.objects.size(), 2U) << describe(r);
  // Left to right in the image: the first is the person on the robot's left (positive azimuth).
  for (std::size_t i = 0; i < 2; ++i) {
    const auto truth = testing::truth_of(scene, i);
    const auto& o = r.objects[i];
    EXPECT_NEAR(o.distance_m, truth.distance_m, kDistanceTolerance * truth.distance_m) << i;
    EXPECT_NEAR(o.azimuth_deg, truth.body_azimuth_deg, kAzimuthTolerance_deg) << i;
  }
  const double apart_m = std::hypot(r.objects[0].position_m.x_m - r.objects[1].position_m.x_m,
                                    r.objects[0].position_m.y_m - r.objects[1].position_m.y_m);
  fmt::print("{}: two people 0.50 m apart -> {:.3f} m apart\n", GetParam(), apart_m);
  // 5 % of 2 m in depth and 2° (7 cm at 2 m) in azimuth for each: well inside ±15 cm.
  EXPECT_NEAR(apart_m, 0.5, 0.15);
}

TEST_P(StereoScenes, AnArmHeldOutMovesTheTorsoByAtMost10cm) {
  // Paper 2 §3.4: "only the torso can be extracted when the human extends his arm". The arm
  // (sim/video.hpp: 65 cm long, to the image's right) at 1.5, 2 and 3 m; the same person and
  // seed with and without it.
  for (const double distance_m : {1.5, 2.0, 3.0}) {
    const auto with_arm = run(cfg_, testing::make_scene({{distance_m, 5.0, true}}, 21));
    const auto without = run(cfg_, testing::make_scene({{distance_m, 5.0, false}}, 21));
    ASSERT_EQ(with_arm.objects.size(), 1U) << distance_m << " m\n" << describe(with_arm);
    ASSERT_EQ(without.objects.size(), 1U) << distance_m << " m\n" << describe(without);
    // The arm is there: right of the body's columns and above the camera's height (the arm is
    // at ~1.35 m, the camera at 1.2 m; below, the floor at the body's feet has its disparity
    // too), pixels at the body's true disparity.
    const auto& body = with_arm.objects[0];
    const auto arm_pixels = [&](const Outcome& r) {
      const cv::Mat& gt = r.truth_disparity_px;
      cv::Mat right_of_body =
          gt(cv::Range(0, gt.rows / 2), cv::Range(body.segment.last_column + 3, gt.cols));
      cv::Mat near;
      cv::inRange(right_of_body, body.disparity_px - 1.0, body.disparity_px + 1.0, near);
      return cv::countNonZero(near);
    };
    // 65 cm × 10 cm at 3 m is 120 × 18 px; without the arm nothing there is that near.
    EXPECT_GT(arm_pixels(with_arm), 1000) << distance_m << " m";
    EXPECT_EQ(arm_pixels(without), 0) << distance_m << " m";
    const auto& a = with_arm.objects[0].position_m;
    const auto& b = without.objects[0].position_m;
    const double moved_m = std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
    fmt::print("{}: arm out at {:.1f} m moves the torso by {:.3f} m\n", GetParam(), distance_m,
               moved_m);
    EXPECT_LE(moved_m, 0.10) << distance_m << " m";
  }
}

TEST_P(StereoScenes, AnEmptyRoomHasNoObjectsWhereverTheRobotLooks) {
  // Walls seen square-on and at slants, corners, the floor: none is a lengthwise object within
  // 4 m (config: objects.max_distance_m) that stands out from its surroundings.
  const auto scene = testing::make_scene({}, 5);
  for (const double yaw : {0.0, 20.0, 40.0, 60.0, 80.0, 90.0, 120.0, 180.0, -45.0, -70.0}) {
    const auto r = run(cfg_, scene, yaw);
    EXPECT_TRUE(r.objects.empty()) << "yaw " << yaw << "\n" << describe(r);
  }
}

TEST_P(StereoScenes, TheRoomsWallNextToAPersonIsNotAnObject) {
  // Issue 11: paper 1's room, the body turned to ~71° towards B (1.3 m away at world 70°, 28 cm
  // in front of the wall y = 3 m), so the wall is 1.5 m away with its nearest point at body
  // ~+19°, next to the blind band. The piece of wall between the blind band and B is 0.2–1.2 m
  // wide and 1.5 m away, but behind everything next to it: at every yaw no object but B.
  const auto scene =
      testing::make_scene({{1.3, 70.0, false, 17}}, 2005, 1.0, 0.12, testing::paper1_room());
  for (const double yaw : {65.0, 68.0, 71.0, 74.0, 77.0}) {
    const auto truth = testing::truth_of(scene, 0, 0.0, yaw);
    const auto r = run(cfg_, scene, yaw);
    for (const auto& o : r.objects) {
      EXPECT_NEAR(o.distance_m, truth.distance_m, kDistanceTolerance * truth.distance_m) << yaw;
      EXPECT_NEAR(o.azimuth_deg, truth.body_azimuth_deg, kAzimuthTolerance_deg) << yaw;
    }
    // B himself at the yaw, with StereoBM (the configured matcher). So close to the wall
    // B's step is near segments.edge_step_fraction (7 px, 14 % of his 51 px at yaw 71°):
    // StereoSGBM's smoothing spreads it over his edge columns, below 12 %, and where his shirt
    // has little texture a column takes the wall's median and splits his run, so at some yaws
    // he is missed.
    if (yaw == 71.0 && GetParam() == "bm") {
      EXPECT_EQ(r.objects.size(), 1U) << describe(r);
    }
  }
}

TEST_P(StereoScenes, TwoPeopleWithTheRoomsWallBetweenThemAreTwoObjects) {
  // Paper 1's room looking ahead (the crossing talkers' start, brought into the matched part of
  // the view): A at 15°, 1.2 m, B at −15°, 2.0 m; between them the far wall, 2.6 m away, hidden
  // by a person on both sides.
  const auto scene = testing::make_scene({{1.2, 15.0, false, 1}, {2.0, -15.0, false, 2}}, 9, 1.0,
                                         0.12, testing::paper1_room());
  const auto r = run(cfg_, scene);
  ASSERT_EQ(r.objects.size(), 2U) << describe(r);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto truth = testing::truth_of(scene, i);
    EXPECT_NEAR(r.objects[i].distance_m, truth.distance_m, kDistanceTolerance * truth.distance_m)
        << i;
    EXPECT_NEAR(r.objects[i].azimuth_deg, truth.body_azimuth_deg, kAzimuthTolerance_deg) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Matchers, StereoScenes, ::testing::Values("bm", "sgbm"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace sigtrack::stereo

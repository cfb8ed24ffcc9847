// When a run of DM_1D stands out (issue 11): a body is in front of what is next to it, a wall is
// not. The maps are drawn from the geometry of the fig. 5 scene at body yaw 71° (robot 1.5 m from
// the wall y = 3 m, so the wall's nearest point is at body +19°, 1.5 m; person B at body −1°,
// 1.3 m), with the configured rig (640×480, 60°, f = 320 / tan 30° = 554.26 px, B = 0.12 m, body
// origin between the cameras) and the matcher's blind band (no disparity in the 96 columns left
// of the search range). Expected columns, distances and azimuths come from the same geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sigtrack/stereo/objects.hpp"

namespace sigtrack::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr int kWidth_px = 640;
constexpr int kHeight_px = 480;
constexpr double kBaseline_m = 0.12;
constexpr int kBlindBand_px = 96;      // config/stereo.yaml: min_disparity 0 + num_disparities 96
constexpr double kBodyWidth_m = 0.45;  // the simulator's cut-out people (sim/video.hpp)
constexpr int kBodyTopRow = 100;       // the body fills the rows below (the column medians)

double focal_px() { return (kWidth_px / 2.0) / std::tan(geometry::deg_to_rad(30.0)); }
double cx_px() { return kWidth_px / 2.0; }

RectifiedRig scene_rig() {
  geometry::PinholeCamera cam(focal_px(), focal_px(), cx_px(), kHeight_px / 2.0, kWidth_px,
                              kHeight_px);
  // The left camera is B/2 to the left (+y) of the body origin.
  return {geometry::StereoRig(cam, kBaseline_m), {0.0, kBaseline_m / 2, 0.0}};
}

// Body-frame lateral offset (y, to the left) of the left camera's ray through column u's centre
// at depth z: the left camera sits at y = B/2.
double ray_y_m(double u, double z_m) {
  return kBaseline_m / 2 - (u + 0.5 - cx_px()) * z_m / focal_px();
}

// A vertical wall whose nearest point is at body azimuth phi, distance D: n·P = D with
// n = (cos phi, sin phi). Along the left camera's ray of column u, P = (Z, B/2 − (u+0.5−cx)·Z/f),
// so Z = (D − B/2·sin phi) / (cos phi − sin phi·(u+0.5−cx)/f) and d = f·B/Z: linear in u (a
// plane's disparity always is), with no feature at the nearest point.
cv::Mat wall(double nearest_azimuth_deg, double nearest_distance_m) {
  const double phi = geometry::deg_to_rad(nearest_azimuth_deg);
  cv::Mat d(kHeight_px, kWidth_px, CV_32F, cv::Scalar(kNaN));
  for (int u = kBlindBand_px; u < kWidth_px; ++u) {
    const double z = (nearest_distance_m - kBaseline_m / 2 * std::sin(phi)) /
                     (std::cos(phi) - std::sin(phi) * (u + 0.5 - cx_px()) / focal_px());
    d.col(u).setTo(focal_px() * kBaseline_m / z);
  }
  return d;
}

// The columns a person covers (a fronto-parallel cut-out 45 cm wide centred on body azimuth az at
// horizontal distance r, as the simulator draws them): pixel centres whose ray meets the cut-out.
struct Columns {
  int first = 0;
  int last = -1;
  double depth_m = 0.0;
  double disparity_px = 0.0;
};

Columns person_columns(double distance_m, double azimuth_deg) {
  const double a = geometry::deg_to_rad(azimuth_deg);
  Columns c;
  c.depth_m = distance_m * std::cos(a);
  c.disparity_px = focal_px() * kBaseline_m / c.depth_m;
  const double y = distance_m * std::sin(a);
  c.first = kWidth_px;
  for (int u = 0; u < kWidth_px; ++u) {
    if (std::abs(ray_y_m(u, c.depth_m) - y) > kBodyWidth_m / 2) continue;
    c.first = std::min(c.first, u);
    c.last = u;
  }
  return c;
}

// Draws the person (nearer than whatever is there) and, optionally, the occlusion shadow the left
// image has left of a nearer surface: the d_person − d_behind columns the right camera cannot see
// (the matcher's left-right check leaves them without a value).
Columns draw_person(cv::Mat& d, double distance_m, double azimuth_deg, bool shadow = true) {
  const auto c = person_columns(distance_m, azimuth_deg);
  for (int u = std::max(c.first, kBlindBand_px); u <= c.last; ++u)
    for (int v = kBodyTopRow; v < kHeight_px; ++v)
      d.at<float>(v, u) = static_cast<float>(c.disparity_px);
  if (shadow && c.first > kBlindBand_px) {
    const float behind = d.at<float>(kHeight_px - 1, c.first - 1);
    const int band = static_cast<int>(std::lround(c.disparity_px - behind));
    for (int u = std::max(kBlindBand_px, c.first - band); u < c.first; ++u)
      for (int v = kBodyTopRow; v < kHeight_px; ++v) d.at<float>(v, u) = kNaN;
  }
  return c;
}

std::string describe(const std::vector<LengthwiseObject>& objects, const ObjectsTrace& trace) {
  std::string s;
  for (const auto& o : objects)
    s += "  object columns " + std::to_string(o.segment.first_column) + ".." +
         std::to_string(o.segment.last_column) + " at " + std::to_string(o.distance_m) + " m, " +
         std::to_string(o.azimuth_deg) + " deg\n";
  for (const auto& r : trace.rejected) s += "  rejected " + r + "\n";
  return s;
}

// The object is the person drawn at (distance, azimuth): its columns, and the position of their
// centre of gravity. Tolerances: the cut-out's edges fall between pixel centres, so the columns'
// centre is within half a pixel of the true centre line (0.5 · Z / f ≈ 1.2 mm at 1.3 m, 0.05°);
// 2 mm and 0.1° cover that.
void expect_person(const LengthwiseObject& o, const Columns& c, double distance_m,
                   double azimuth_deg) {
  EXPECT_EQ(o.segment.first_column, std::max(c.first, kBlindBand_px));
  EXPECT_EQ(o.segment.last_column, c.last);
  EXPECT_NEAR(o.depth_m, c.depth_m, 1e-6);  // the person's own disparity: Z = f·B/d exactly
  if (c.first >= kBlindBand_px && c.last < kWidth_px - 1) {
    EXPECT_NEAR(o.distance_m, distance_m, 0.002);
    EXPECT_NEAR(o.azimuth_deg, azimuth_deg, 0.1);
  }
}

TEST(StandsOut, APlaneHasALinearDisparitySoTheWallsRunsAreCutSmoothly) {
  // The geometry the rest relies on: across the view the wall's disparity falls linearly from
  // the border (nearer, to the left) to the right; its slope is −B·sin(phi) / (D − B/2·sin(phi))
  // per column (the left camera is B/2 nearer the wall than the body origin) =
  // −0.12·0.3256 / (1.5 − 0.0195) = −0.0264 px.
  const cv::Mat d = wall(19.0, 1.5);
  const double slope = (d.at<float>(0, 600) - d.at<float>(0, 100)) / 500.0;
  const double sin_phi = std::sin(geometry::deg_to_rad(19.0));
  // 1e-5 px per column: float storage of d (≈ 45 px to 7 digits) over 500 columns.
  EXPECT_NEAR(slope, -kBaseline_m * sin_phi / (1.5 - kBaseline_m / 2 * sin_phi), 1e-5);
  const auto dm1d = column_disparities(d, ObjectsConfig{});
  const auto runs = segment_similar_runs(dm1d, ObjectsConfig{});
  ASSERT_GE(runs.size(), 2U);
  EXPECT_EQ(runs.front().first_column, kBlindBand_px);
  EXPECT_EQ(runs.front().left, RunSide::kBorder);
  for (std::size_t i = 0; i + 1 < runs.size(); ++i) {
    EXPECT_EQ(runs[i].right, RunSide::kSmooth) << i;
    EXPECT_EQ(runs[i + 1].left, RunSide::kSmooth) << i;
  }
  EXPECT_EQ(runs.back().right, RunSide::kBorder);
}

TEST(StandsOut, AWallAloneAtItsNearestPointIsNotAnObject) {
  // Seen obliquely (nearest point at +19°, near the blind band) and square-on (nearest point at
  // 0°, constant disparity across the view): no object.
  for (const double phi_deg : {19.0, 0.0, -10.0}) {
    const cv::Mat d = wall(phi_deg, 1.5);
    ObjectsTrace trace;
    const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
    EXPECT_TRUE(objects.empty()) << phi_deg << " deg\n" << describe(objects, trace);
  }
}

TEST(StandsOut, AWallCutOffByTheBorderAndAPersonInFrontIsNotAnObject) {
  // Issue 11: B at body −1°, 1.3 m in front of the wall. Between the blind band and B lies a
  // piece of wall 0.2–1.2 m wide and 1.5 m away, at the border on its left and hidden by B on its
  // right: it is in front of nothing. B is in front of the wall on both sides.
  for (const bool shadow : {false, true}) {
    cv::Mat d = wall(19.0, 1.5);
    const auto b = draw_person(d, 1.3, -1.0, shadow);
    // The piece of wall would pass the width and distance filters: 96..(b.first − 1), at the
    // wall's disparity there (≈ 46 px → 1.45 m; ≈ 160 px · 1.45 / 554 ≈ 0.42 m wide).
    const double wall_d = d.at<float>(kHeight_px - 1, kBlindBand_px + 50);
    const double piece_m = (b.first - kBlindBand_px) * kBaseline_m / wall_d;
    ASSERT_GT(piece_m, 0.2);
    ASSERT_LT(piece_m, 1.2);
    ObjectsTrace trace;
    const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
    ASSERT_EQ(objects.size(), 1U) << "shadow " << shadow << "\n" << describe(objects, trace);
    expect_person(objects[0], b, 1.3, -1.0);
    EXPECT_EQ(objects[0].segment.left, RunSide::kInFront);
    EXPECT_EQ(objects[0].segment.right, RunSide::kInFront);
    ASSERT_FALSE(trace.runs.empty());
    EXPECT_EQ(trace.runs.front().left, RunSide::kBorder);
    EXPECT_EQ(trace.runs.front().right, RunSide::kOccluded);
  }
}

TEST(StandsOut, AWallSeenBetweenTwoPeopleIsNotAnObject) {
  // Two people 1.3 m away at +12° and −18° (centres 2 · 1.3 · sin 15° = 0.67 m apart): about
  // 0.25 m of wall between their cut-outs (less B's shadow), hidden by a person on both sides.
  // Both people are objects, the wall is not.
  cv::Mat d = wall(19.0, 1.5);
  const auto a = draw_person(d, 1.3, 12.0);
  const auto b = draw_person(d, 1.3, -18.0);
  // The wall between passes the width filter on its own: w·B/d within 0.2..1.2 m.
  int visible = 0;
  for (int u = a.last + 1; u < b.first; ++u) visible += std::isnan(d.at<float>(479, u)) ? 0 : 1;
  const double between_m = visible * kBaseline_m / d.at<float>(479, a.last + 1);
  ASSERT_GT(between_m, 0.2);
  ASSERT_LT(between_m, 1.2);
  ObjectsTrace trace;
  const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
  ASSERT_EQ(objects.size(), 2U) << describe(objects, trace);
  expect_person(objects[0], a, 1.3, 12.0);
  expect_person(objects[1], b, 1.3, -18.0);
  bool wall_between_rejected = false;
  for (const auto& s : trace.runs)
    if (s.first_column > a.last && s.last_column < b.first)
      wall_between_rejected = s.left == RunSide::kOccluded && s.right == RunSide::kOccluded;
  EXPECT_TRUE(wall_between_rejected) << describe(objects, trace);
}

TEST(StandsOut, APersonAtTheBorderIsStillAnObject) {
  // Cut by the blind band: at +22°, 1.2 m the cut-out spans columns ~14..~238, of which 96.. have
  // disparities; in front of the wall on its right. Cut by the image's right edge: at −27°,
  // 1.5 m. Both are objects with their visible columns, at their own depth.
  {
    cv::Mat d = wall(19.0, 1.5);
    const auto p = draw_person(d, 1.2, 22.0);
    ASSERT_LT(p.first, kBlindBand_px);
    ASSERT_GT(p.last - kBlindBand_px, 8);
    ObjectsTrace trace;
    const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
    ASSERT_EQ(objects.size(), 1U) << describe(objects, trace);
    expect_person(objects[0], p, 1.2, 22.0);
    EXPECT_EQ(objects[0].segment.left, RunSide::kBorder);
    EXPECT_EQ(objects[0].segment.right, RunSide::kInFront);
  }
  {
    cv::Mat d = wall(-10.0, 2.0);
    const auto p = draw_person(d, 1.5, -27.0);
    ASSERT_EQ(p.last, kWidth_px - 1);
    ObjectsTrace trace;
    const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
    ASSERT_EQ(objects.size(), 1U) << describe(objects, trace);
    expect_person(objects[0], p, 1.5, -27.0);
    EXPECT_EQ(objects[0].segment.left, RunSide::kInFront);
    EXPECT_EQ(objects[0].segment.right, RunSide::kBorder);
  }
}

TEST(StandsOut, TwoPeopleSideBySideOneHalfHiddenAreTwoObjects) {
  // The nearer at 1.2 m, −5°; the farther at 1.8 m, +9° (its right part behind the nearer one's
  // left part and its shadow). The farther is in front of the wall on its left, hidden on its
  // right; the nearer is in front of both.
  cv::Mat d = wall(19.0, 2.4);
  const auto far = draw_person(d, 1.8, 9.0);
  const auto near = draw_person(d, 1.2, -5.0);
  ASSERT_LT(near.first, far.last);  // they overlap in the image
  ObjectsTrace trace;
  const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
  ASSERT_EQ(objects.size(), 2U) << describe(objects, trace);
  EXPECT_EQ(objects[0].segment.first_column, far.first);
  EXPECT_NEAR(objects[0].depth_m, far.depth_m, 1e-6);
  EXPECT_EQ(objects[0].segment.left, RunSide::kInFront);
  EXPECT_EQ(objects[0].segment.right, RunSide::kOccluded);
  expect_person(objects[1], near, 1.2, -5.0);
}

TEST(StandsOut, AStretchWithoutValuesIsAShadowOnlyLeftOfTheNearerSide) {
  // 1-D: background at 40 px, a body at 50 px in columns 60..99. Left of the body a gap of 8
  // columns: its shadow is 50 − 40 = 10 px wide, so 8 is within it and the step counts (in front;
  // the background sees it as occluded). The same gap right of the body is no shadow (a nearer
  // surface's right edge casts none): beyond it is unknown.
  const auto map = [](int gap_left, int gap_right) {
    std::vector<float> dm1d(200, 40.0F);
    for (int u = 60; u <= 99; ++u) dm1d[static_cast<std::size_t>(u)] = 50.0F;
    for (int u = 60 - gap_left; u < 60; ++u) dm1d[static_cast<std::size_t>(u)] = kNaN;
    for (int u = 100; u < 100 + gap_right; ++u) dm1d[static_cast<std::size_t>(u)] = kNaN;
    return dm1d;
  };
  const ObjectsConfig c;  // max_gap_px 4
  auto runs = segment_similar_runs(map(8, 0), c);
  ASSERT_EQ(runs.size(), 3U);
  EXPECT_EQ(runs[1].left, RunSide::kInFront);
  EXPECT_EQ(runs[0].right, RunSide::kOccluded);
  runs = segment_similar_runs(map(0, 8), c);
  ASSERT_EQ(runs.size(), 3U);
  EXPECT_EQ(runs[1].left, RunSide::kInFront);
  EXPECT_EQ(runs[1].right, RunSide::kBlank);
  EXPECT_EQ(runs[2].left, RunSide::kBlank);
  // Wider than shadow + max_gap (10 + 4 columns): unknown on that side as well.
  runs = segment_similar_runs(map(15, 0), c);
  ASSERT_EQ(runs.size(), 3U);
  EXPECT_EQ(runs[1].left, RunSide::kBlank);
}

TEST(StandsOut, APieceOfWallBetweenTheBorderAndABlankPatchIsNotAnObject) {
  // A textureless patch (columns 200..230 without values) on the oblique wall: the piece 96..199
  // (≈ 0.26 m at ≈ 1.45 m) is at the border on one side, and at the same surface beyond a blank
  // stretch on the other: nothing says it stands out.
  cv::Mat d = wall(19.0, 1.5);
  d.colRange(200, 231).setTo(kNaN);
  ObjectsTrace trace;
  const auto objects = find_lengthwise_objects(d, scene_rig(), ObjectsConfig{}, &trace);
  EXPECT_TRUE(objects.empty()) << describe(objects, trace);
}

}  // namespace
}  // namespace sigtrack::stereo

// The column median (paper 2, Eq. 9–10), the segmentation of DM_1D into runs of similar
// disparity, the centre of gravity of a run's region and triangulation, on hand-made disparity
// maps whose answers are worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sigtrack/stereo/objects.hpp"

namespace sigtrack::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A W×H map filled with `value`.
cv::Mat filled(int w, int h, float value) { return cv::Mat(h, w, CV_32F, cv::Scalar(value)); }

void fill_rect(cv::Mat& m, int u0, int u1, int v0, int v1, float value) {
  m(cv::Range(v0, v1 + 1), cv::Range(u0, u1 + 1)).setTo(value);
}

// f = 500 px, B = 0.1 m, principal point at (cx, cy) = (w/2, h/2); body origin at the midpoint.
RectifiedRig rig(int w, int h) {
  geometry::PinholeCamera cam(500.0, 500.0, w / 2.0, h / 2.0, w, h);
  return {geometry::StereoRig(cam, 0.1), {0.0, 0.05, 0.0}};
}

TEST(ColumnMedian, EachColumnIsTheMedianOfItsValidValues) {
  // Column 0: 1, 2, 3, 4, 100 → median 3 (Eq. 9; the 100 is an outlier a mean would follow).
  // Column 1: 5, NaN, 7, NaN, 9 → median of {5, 7, 9} = 7.
  // Column 2: 2, 4, NaN, NaN, NaN → 2 of 5 valid, below min_valid_fraction 0.5 → no value.
  // Column 3: 1, 2, 3, 4, NaN → even count: (2 + 3) / 2 = 2.5.
  cv::Mat d = (cv::Mat_<float>(5, 4) << 1, 5, 2, 1,  //
               2, kNaN, 4, 2,                        //
               3, 7, kNaN, 3,                        //
               4, kNaN, kNaN, 4,                     //
               100, 9, kNaN, kNaN);
  ObjectsConfig c;
  c.min_valid_fraction = 0.5;  // 3 of 5 pixels (ceil(2.5))
  const auto dm1d = column_disparities(d, c);
  ASSERT_EQ(dm1d.size(), 4U);
  EXPECT_FLOAT_EQ(dm1d[0], 3.0F);
  EXPECT_FLOAT_EQ(dm1d[1], 7.0F);
  EXPECT_TRUE(std::isnan(dm1d[2]));
  EXPECT_FLOAT_EQ(dm1d[3], 2.5F);
  // The mean (not the paper's) follows the outlier: (1+2+3+4+100)/5 = 22.
  c.column_statistic = ColumnStatistic::kMean;
  EXPECT_FLOAT_EQ(column_disparities(d, c)[0], 22.0F);
}

TEST(ColumnMedian, AnArmHeldOutDoesNotChangeTheMedianOfItsColumns) {
  // Background 10 px everywhere; a body (d = 30) in columns 40..59 over rows 20..99; an arm
  // (d = 30) in columns 60..89, rows 40..49: 10 of 100 rows, so those columns' median stays 10.
  cv::Mat d = filled(120, 100, 10.0F);
  fill_rect(d, 40, 59, 20, 99, 30.0F);
  fill_rect(d, 60, 89, 40, 49, 30.0F);
  const auto dm1d = column_disparities(d, ObjectsConfig{});
  for (int u = 40; u <= 59; ++u) EXPECT_FLOAT_EQ(dm1d[static_cast<std::size_t>(u)], 30.0F) << u;
  for (int u = 60; u <= 89; ++u) EXPECT_FLOAT_EQ(dm1d[static_cast<std::size_t>(u)], 10.0F) << u;
}

TEST(Segments, RunsOfSimilarDisparityWithTheirEdges) {
  // 10 px background, an object at 30 px in columns 20..39 with one invalid column (25) inside
  // and one column of 30.5 (within max(1, 0.06·30 = 1.8) px of the run's mean).
  std::vector<float> dm1d(60, 10.0F);
  for (int u = 20; u <= 39; ++u) dm1d[static_cast<std::size_t>(u)] = 30.0F;
  dm1d[25] = kNaN;
  dm1d[30] = 30.5F;
  const auto runs = segment_similar_runs(dm1d, ObjectsConfig{});
  ASSERT_EQ(runs.size(), 3U);
  EXPECT_EQ(runs[1].first_column, 20);
  EXPECT_EQ(runs[1].last_column, 39);
  // Mean over the 19 valid columns: (18·30 + 30.5) / 19.
  EXPECT_NEAR(runs[1].disparity_px, (18 * 30.0 + 30.5) / 19.0, 1e-9);
  // 30 → 10 on both sides: a step of 20 ≥ max(2, 0.12·30) down to something farther.
  EXPECT_EQ(runs[1].left, RunSide::kInFront);
  EXPECT_EQ(runs[1].right, RunSide::kInFront);
  // The background runs meet the image border on their outer sides and the nearer object on
  // their inner sides.
  EXPECT_EQ(runs[0].left, RunSide::kBorder);
  EXPECT_EQ(runs[0].right, RunSide::kOccluded);
  EXPECT_EQ(runs[2].left, RunSide::kOccluded);
  EXPECT_EQ(runs[2].right, RunSide::kBorder);
}

TEST(Segments, AGapWiderThanMaxGapSplitsARun) {
  ObjectsConfig c;
  c.max_gap_px = 2;
  std::vector<float> dm1d(30, 20.0F);
  for (int u = 10; u <= 12; ++u) dm1d[static_cast<std::size_t>(u)] = kNaN;  // 3 > 2 columns
  const auto runs = segment_similar_runs(dm1d, c);
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0].last_column, 9);
  EXPECT_EQ(runs[1].first_column, 13);
  // Each sees the other at the same disparity across a long invalid stretch: what is in the gap
  // is unknown (a blank patch of the same surface, or of a body's clothes).
  EXPECT_EQ(runs[0].right, RunSide::kBlank);
  EXPECT_EQ(runs[1].left, RunSide::kBlank);
}

TEST(Segments, ASlantedWallMakesRunsThatDoNotStandOut) {
  // Disparity rising 0.2 px per column (a wall seen at a slant): runs end where the value leaves
  // the tolerance, but across each cut the disparity changes by 0.2 px, not a step.
  std::vector<float> dm1d(200);
  for (int u = 0; u < 200; ++u) dm1d[static_cast<std::size_t>(u)] = 15.0F + 0.2F * u;
  const ObjectsConfig c;
  const auto runs = segment_similar_runs(dm1d, c);
  ASSERT_GE(runs.size(), 3U);
  for (std::size_t i = 1; i + 1 < runs.size(); ++i) {
    EXPECT_EQ(runs[i].left, RunSide::kSmooth) << i;
    EXPECT_EQ(runs[i].right, RunSide::kSmooth) << i;
  }
  // So none of them is an object (the map: every row is the ramp).
  cv::Mat d(100, 200, CV_32F);
  for (int v = 0; v < 100; ++v)
    for (int u = 0; u < 200; ++u) d.at<float>(v, u) = dm1d[static_cast<std::size_t>(u)];
  ObjectsTrace trace;
  EXPECT_TRUE(find_lengthwise_objects(d, rig(200, 100), c, &trace).empty());
  EXPECT_FALSE(trace.rejected.empty());
}

TEST(CentreOfGravity, IsTheMeanPixelPositionOfTheRegion) {
  // Body at d = 25 in columns 50..69 (20 columns), rows 10..89; background 5. Pixel centres are
  // at +0.5, so the region's centre is u = (50 + 69)/2 + 0.5 = 60, v = (10 + 89)/2 + 0.5 = 50.
  cv::Mat d = filled(160, 100, 5.0F);
  fill_rect(d, 50, 69, 10, 89, 25.0F);
  Segment s;
  s.first_column = 50;
  s.last_column = 69;
  s.disparity_px = 25.0;
  const auto o = region_of(d, s, ObjectsConfig{});
  EXPECT_EQ(o.pixels, 20U * 80U);
  EXPECT_DOUBLE_EQ(o.centre_u_px, 60.0);
  EXPECT_DOUBLE_EQ(o.centre_v_px, 50.0);
  EXPECT_DOUBLE_EQ(o.disparity_px, 25.0);
  EXPECT_DOUBLE_EQ(o.support, 0.8);  // 80 of 100 rows
}

TEST(Triangulation, DepthIsFBOverDAndTheAzimuthIsFromTheBodyOrigin) {
  // f = 500 px, B = 0.1 m, d = 25 px → Z = 500·0.1/25 = 2 m. Centre at u = cx + 100 px: the left
  // camera sees the point 100·2/500 = 0.4 m to the right (y = −0.4); the body origin is 5 cm to
  // the right of the left camera, so y_body = −0.4 + 0.05 = −0.35 m: azimuth atan2(−0.35, 2).
  LengthwiseObject o;
  o.segment.first_column = 240;
  o.segment.last_column = 279;  // 40 px wide → 40·2/500 = 0.16 m
  o.centre_u_px = 260.0 + 100.0;
  o.centre_v_px = 120.0 - 50.0;  // 50 px above cy: z = 50·2/500 = 0.2 m
  o.disparity_px = 25.0;
  triangulate(rig(520, 240), ObjectsConfig{}, o);
  EXPECT_DOUBLE_EQ(o.depth_m, 2.0);
  EXPECT_NEAR(o.position_m.y_m, -0.35, 1e-12);
  EXPECT_NEAR(o.position_m.z_m, 0.2, 1e-12);
  EXPECT_NEAR(o.azimuth_deg, geometry::rad_to_deg(std::atan2(-0.35, 2.0)), 1e-9);
  EXPECT_NEAR(o.distance_m, std::hypot(2.0, 0.35), 1e-12);
  EXPECT_NEAR(o.elevation_deg, geometry::rad_to_deg(std::atan2(0.2, std::hypot(2.0, 0.35))), 1e-9);
  EXPECT_NEAR(o.width_m, 0.16, 1e-12);
}

TEST(LengthwiseObjects, TheWholeChainOnAHandMadeMap) {
  // 640×480, f = 500, B = 0.1: background at d = 10 (5 m), two bodies at d = 25 (2 m): columns
  // 100..149 and 400..459, rows 100..479. Widths 50·2/500 = 0.2 m and 60·2/500 = 0.24 m.
  cv::Mat d = filled(640, 480, 10.0F);
  fill_rect(d, 100, 149, 100, 479, 25.0F);
  fill_rect(d, 400, 459, 100, 479, 25.0F);
  ObjectsConfig c;
  c.min_width_m = 0.15;
  const auto objects = find_lengthwise_objects(d, rig(640, 480), c);
  ASSERT_EQ(objects.size(), 2U);
  EXPECT_EQ(objects[0].segment.first_column, 100);
  EXPECT_EQ(objects[0].segment.last_column, 149);
  EXPECT_DOUBLE_EQ(objects[0].centre_u_px, 125.0);  // (100 + 149)/2 + 0.5
  EXPECT_DOUBLE_EQ(objects[0].depth_m, 2.0);
  EXPECT_EQ(objects[1].segment.first_column, 400);
  EXPECT_NEAR(objects[1].width_m, 0.24, 1e-12);
  // The background (5 m) is beyond max_distance_m (4 m): not an object.
  c.max_distance_m = 6.0;
  c.max_width_m = 100.0;
  // Now the background runs are near enough and wide enough, but each is behind everything next
  // to it (the border and a body, or two bodies): in front of nothing, so still not an object.
  ObjectsTrace trace;
  EXPECT_EQ(find_lengthwise_objects(d, rig(640, 480), c, &trace).size(), 2U);
  ASSERT_EQ(trace.rejected.size(), 3U);
  EXPECT_NE(trace.rejected[0].find("left border, right occluded"), std::string::npos)
      << trace.rejected[0];
  EXPECT_NE(trace.rejected[1].find("left occluded, right occluded"), std::string::npos)
      << trace.rejected[1];
}

TEST(LengthwiseObjects, ConfigErrorsNameTheField) {
  ObjectsConfig c;
  c.max_width_m = c.min_width_m;
  try {
    c.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_width_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigtrack::stereo

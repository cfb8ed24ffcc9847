// Frames, head, camera and stereo models against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack::geometry {
namespace {

// Values below are computed by hand to 4–6 digits; 1e-9 is for exact identities only.
constexpr double kExact = 1e-9;

TEST(WrapDeg, WrapsToHalfOpenInterval) {
  EXPECT_NEAR(wrap_deg(190.0), -170.0, kExact);
  EXPECT_NEAR(wrap_deg(-190.0), 170.0, kExact);
  EXPECT_NEAR(wrap_deg(180.0), 180.0, kExact);
  EXPECT_NEAR(wrap_deg(-180.0), 180.0, kExact);  // −180 is not in (−180, 180]
  EXPECT_NEAR(wrap_deg(540.0), 180.0, kExact);
  EXPECT_NEAR(wrap_deg(360.0), 0.0, kExact);
  EXPECT_NEAR(wrap_deg(-725.0), -5.0, kExact);
}

TEST(AngleDiff, TakesTheShortWayRound) {
  EXPECT_NEAR(angle_diff_deg(10.0, 350.0), 20.0, kExact);
  EXPECT_NEAR(angle_diff_deg(350.0, 10.0), -20.0, kExact);
  EXPECT_NEAR(angle_diff_deg(-170.0, 170.0), 20.0, kExact);
}

TEST(Frames, WorldPointInTurnedBody) {
  // Body at (1, 2) turned 90° left: its forward axis is world +y, its left axis world −x.
  const BodyPose body{{1.0, 2.0, 0.5}, 90.0};
  const Point3 ahead = world_to_body({1.0, 3.0, 0.5}, body);
  EXPECT_NEAR(ahead.x_m, 1.0, kExact);
  EXPECT_NEAR(ahead.y_m, 0.0, kExact);
  EXPECT_NEAR(ahead.z_m, 0.0, kExact);
  const Point3 left = world_to_body({0.0, 2.0, 1.5}, body);
  EXPECT_NEAR(left.x_m, 0.0, kExact);
  EXPECT_NEAR(left.y_m, 1.0, kExact);
  EXPECT_NEAR(left.z_m, 1.0, kExact);
  EXPECT_NEAR(azimuth_deg(left), 90.0, kExact);

  const Point3 back = body_to_world(world_to_body({3.0, -1.0, 2.0}, body), body);
  EXPECT_NEAR(back.x_m, 3.0, kExact);
  EXPECT_NEAR(back.y_m, -1.0, kExact);
  EXPECT_NEAR(back.z_m, 2.0, kExact);
}

TEST(Frames, AzimuthsBetweenFrames) {
  EXPECT_NEAR(body_to_world_azimuth_deg(30.0, 170.0), -160.0, kExact);
  EXPECT_NEAR(world_to_body_azimuth_deg(-160.0, 170.0), 30.0, kExact);
  EXPECT_NEAR(world_to_body_azimuth_deg(0.0, 30.0), -30.0, kExact);
}

TEST(Frames, DirectionOfAPoint) {
  const Point3 p{3.0, 4.0, 5.0};
  EXPECT_NEAR(azimuth_deg(p), 53.1301, 1e-4);  // atan(4/3)
  EXPECT_NEAR(horizontal_distance_m(p), 5.0, kExact);
  EXPECT_NEAR(elevation_deg(p), 45.0, kExact);
  EXPECT_NEAR(distance_m(p), std::sqrt(50.0), kExact);
}

TEST(HeadModel, WoodworthHandValues) {
  const HeadModel head;  // r = 0.09 m, c = 343 m/s
  EXPECT_NEAR(head.itd_s(0.0), 0.0, kExact);
  // 90°: 0.09 · (π/2 + 1) / 343 = 0.674553 ms
  EXPECT_NEAR(head.itd_s(90.0) * 1e3, 0.674553, 1e-6);
  // 30°: 0.09 · (π/6 + 0.5) / 343 = 0.268582 ms
  EXPECT_NEAR(head.itd_s(30.0) * 1e3, 0.268582, 1e-6);
  EXPECT_NEAR(head.itd_s(-30.0), -head.itd_s(30.0), kExact);  // right side is negative
  // Behind the ears the sphere mirrors front to back.
  EXPECT_NEAR(head.itd_s(150.0), head.itd_s(30.0), kExact);
  EXPECT_NEAR(head.itd_s(-120.0), head.itd_s(-60.0), kExact);
  EXPECT_NEAR(head.itd_s(180.0), 0.0, kExact);
  EXPECT_NEAR(head.left_ear_m().y_m, 0.09, kExact);
  EXPECT_NEAR(head.right_ear_m().y_m, -0.09, kExact);
}

TEST(HeadModel, FitsKemarMeasuredDelays) {
  // DATA.md: KEMAR measures about 0.25/0.52/0.73 ms at 30/60/90°. The sphere gives
  // 0.269/0.502/0.675 ms: a dummy head is not a sphere (its ears sit behind and below the
  // centre, the pinnae add path) and Woodworth is a high-frequency ray model, so the fit is
  // within 0.06 ms (≈3 samples at 48 kHz, ~8 % at 90°), not exact. A wrong radius or a degree/
  // radian slip misses this by far more.
  const HeadModel head;
  constexpr double kFitTolerance_ms = 0.06;
  EXPECT_NEAR(head.itd_s(30.0) * 1e3, 0.25, kFitTolerance_ms);
  EXPECT_NEAR(head.itd_s(60.0) * 1e3, 0.52, kFitTolerance_ms);
  EXPECT_NEAR(head.itd_s(90.0) * 1e3, 0.73, kFitTolerance_ms);
}

TEST(PinholeCamera, FromHorizontalFieldOfView) {
  const auto cam = PinholeCamera::from_hfov(640, 480, 90.0);
  EXPECT_NEAR(cam.fx_px(), 320.0, kExact);  // 320 / tan 45°
  EXPECT_NEAR(cam.fy_px(), 320.0, kExact);
  EXPECT_NEAR(cam.cx_px(), 320.0, kExact);
  EXPECT_NEAR(cam.cy_px(), 240.0, kExact);
  EXPECT_NEAR(cam.hfov_deg(), 90.0, kExact);
  EXPECT_NEAR(cam.vfov_deg(), 73.7398, 1e-4);  // 2 atan(240/320)
}

TEST(PinholeCamera, ProjectsAndBackProjects) {
  const auto cam = PinholeCamera::from_hfov(640, 480, 90.0);
  // 2 m ahead, 1 m to the right, 0.5 m up: u = 320 + 320·1/2, v = 240 − 320·0.5/2.
  const auto px = cam.project({2.0, -1.0, 0.5});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->u, 480.0, kExact);
  EXPECT_NEAR(px->v, 160.0, kExact);
  EXPECT_NEAR(cam.pixel_azimuth_deg(480.0), -26.5651, 1e-4);  // atan(−1/2)
  // Elevation of (2, −1, 0.5): atan(0.5 / √5) = 12.6044°.
  EXPECT_NEAR(cam.pixel_elevation_deg(480.0, 160.0), 12.6044, 1e-4);
  EXPECT_NEAR(cam.pixel_azimuth_deg(320.0), 0.0, kExact);
  EXPECT_FALSE(cam.project({-1.0, 0.0, 0.0}).has_value());
  EXPECT_NEAR(cam.projected_size_px(0.16, 2.0), 25.6, kExact);
}

TEST(PinholeCamera, InViewAtTheEdges) {
  const auto cam = PinholeCamera::from_hfov(640, 480, 90.0);
  EXPECT_TRUE(cam.in_view({1.0, 0.99, 0.0}));   // 44.7° left: u = 3.2
  EXPECT_FALSE(cam.in_view({1.0, 1.01, 0.0}));  // 45.3° left: u < 0
  EXPECT_TRUE(cam.in_view({1.0, -0.99, 0.0}));  // right edge, u = 636.8
  EXPECT_FALSE(cam.in_view({1.0, -1.0, 0.0}));  // u = 640 is past the last column
  EXPECT_FALSE(cam.in_view({1.0, 0.0, 0.76}));  // above the top row (v < 0)
  EXPECT_FALSE(cam.in_view({-1.0, 0.0, 0.0}));  // behind
}

TEST(StereoRig, DisparityAndDepth) {
  const StereoRig rig(PinholeCamera::from_hfov(640, 480, 90.0), 0.1);
  EXPECT_NEAR(rig.disparity_px(2.0), 16.0, kExact);  // 320 · 0.1 / 2
  ASSERT_TRUE(rig.depth_m(16.0).has_value());
  EXPECT_NEAR(*rig.depth_m(16.0), 2.0, kExact);
  EXPECT_NEAR(*rig.depth_m(64.0), 0.5, kExact);
  EXPECT_FALSE(rig.depth_m(0.0).has_value());
}

}  // namespace
}  // namespace sigtrack::geometry

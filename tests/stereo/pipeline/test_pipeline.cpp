// StereoPipeline's event (one v1::StereoFrame per pair, every object, the pair's capture time),
// its calibration choice and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "../../support/temp_dir.hpp"
#include "../support/stereo_scenes.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/stereo_pipeline.hpp"

#ifndef SIGTRACK_CONFIG_DIR
#error "SIGTRACK_CONFIG_DIR must name the source tree's config/"
#endif

namespace sigtrack::stereo {
namespace {

StereoConfig load_config() {
  const auto doc = config::load_config_file(std::string(SIGTRACK_CONFIG_DIR) + "/stereo.yaml");
  return load_stereo_config(doc.root().section("stereo"));
}

TEST(StereoPipeline, OneEventPerPairWithEveryObjectAndTheCaptureTime) {
  const auto scene = testing::make_scene({{2.0, 8.0}, {2.5, -8.0, false, 2}});
  const auto pair = testing::render(scene);
  StereoPipeline p(load_config(), testing::scene_calibration(scene));
  const clock::Nanos t = 123'456'789'000;
  const auto e = p.process(pair.left, pair.right, t, 41);
  EXPECT_EQ(e.header().capture_time_ns(), t);
  EXPECT_EQ(e.header().local_capture_time_ns(), t);
  EXPECT_EQ(e.frame_index(), 41U);
  EXPECT_EQ(e.image_width_px(), 640U);
  EXPECT_EQ(e.image_height_px(), 480U);
  EXPECT_GT(e.valid_fraction(), 0.5);
  EXPECT_LE(e.valid_fraction(), 1.0);
  ASSERT_EQ(e.objects_size(), 2);
  // Left to right in the image: the person on the robot's left first.
  EXPECT_GT(e.objects(0).azimuth_deg(), e.objects(1).azimuth_deg());
  for (const auto& o : e.objects()) {
    // The fields agree with each other: distance and azimuth are of (x, y), Z = f·B/d.
    EXPECT_NEAR(o.distance_m(), std::hypot(o.x_m(), o.y_m()), 1e-9);
    EXPECT_NEAR(o.azimuth_deg(), geometry::rad_to_deg(std::atan2(o.y_m(), o.x_m())), 1e-9);
    EXPECT_NEAR(o.depth_m(), p.rig().camera().fx_px() * 0.12 / o.disparity_px(), 1e-9);
    EXPECT_LE(o.first_column_px(), o.centre_u_px());
    EXPECT_GE(o.last_column_px() + 1, o.centre_u_px());
    EXPECT_GT(o.support(), 0.3);
    EXPECT_LE(o.support(), 1.0);
    EXPECT_GT(o.width_m(), 0.3);
  }
  EXPECT_EQ(p.stats().pairs, 1U);
  EXPECT_EQ(p.stats().objects, 2U);
  // The same pair again is a second event; nothing is carried over between pairs.
  const auto again = p.process(pair.left, pair.right, t + 50'000'000, 42);
  EXPECT_EQ(again.objects_size(), 2);
  EXPECT_DOUBLE_EQ(again.objects(0).distance_m(), e.objects(0).distance_m());
}

TEST(StereoPipeline, PairsThatDoNotFitAreErrorsNamingThePair) {
  StereoPipeline p(load_config(), ideal_calibration({640, 480}, 60.0, 0.12));
  const cv::Mat big(480, 640, CV_8UC3, cv::Scalar(0)), small(240, 320, CV_8UC3, cv::Scalar(0));
  try {
    p.process(small, small, 0, 7);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame pair 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.process(big, small, 0, 8), std::invalid_argument);
  EXPECT_THROW(p.process(cv::Mat(), big, 0, 9), std::invalid_argument);
  EXPECT_EQ(p.stats().pairs, 0U);
}

TEST(StereoPipeline, TheCalibrationIsTheFileElseTheConfiguredRig) {
  sigtrack::testing::TempDir dir("stereo-pipeline");
  RigConfig rig;
  rig.hfov_deg = 50.0;
  rig.baseline_m = 0.2;
  const auto fallback = resolve_calibration(rig, {320, 240});
  EXPECT_EQ(fallback.model, CalibrationModel::kIdeal);
  EXPECT_DOUBLE_EQ(fallback.baseline_m, 0.2);
  rig.calibration_file = dir / "missing.yaml";
  try {
    resolve_calibration(rig, {320, 240});
    FAIL() << "no error";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
  write_calibration_file(dir / "rig.yaml", ideal_calibration({320, 240}, 70.0, 0.3));
  rig.calibration_file = dir / "rig.yaml";
  EXPECT_DOUBLE_EQ(resolve_calibration(rig, {320, 240}).baseline_m, 0.3);
}

TEST(StereoPipeline, TheAffineFallbackRealignsAnUncalibratedRightCamera) {
  // Paper 2: "left and right images are calibrated by affine transformation in advance". The
  // right camera of the simulated rig is bent: its rows 4 px lower plus 0.3 % of u (a small
  // tilt). The alignment found from the pair itself restores the person's position.
  const auto scene = testing::make_scene({{2.0, 4.0}}, 17);
  const auto truth = testing::truth_of(scene, 0);
  const auto pair = testing::render(scene);
  cv::Mat bent;
  cv::warpAffine(pair.right, bent, cv::Matx23d(1, 0, 0, 0.003, 1, 4), pair.right.size());
  auto cal = testing::scene_calibration(scene);
  cal.model = CalibrationModel::kAffine;
  cal.affine_right = estimate_affine_alignment(pair.left, bent).affine_right;
  StereoPipeline aligned(load_config(), cal);
  const auto e = aligned.process(pair.left, bent, 0, 0);
  StereoPipeline unaligned(load_config(), testing::scene_calibration(scene));
  const auto u = unaligned.process(pair.left, bent, 0, 0);
  std::printf("bent right camera: valid pixels %.2f unaligned, %.2f with the affine warp\n",
              u.valid_fraction(), e.valid_fraction());
  ASSERT_EQ(e.objects_size(), 1);
  // The tolerances: 5 % of the distance, 2° of azimuth.
  EXPECT_NEAR(e.objects(0).distance_m(), truth.distance_m, 0.05 * truth.distance_m);
  EXPECT_NEAR(e.objects(0).azimuth_deg(), truth.body_azimuth_deg, 2.0);
  // Rows 4 px apart defeat much of the block matching: the warp recovers valid pixels.
  EXPECT_GT(e.valid_fraction(), u.valid_fraction());
}

TEST(StereoPipeline, TheConfigFileIsReadWithEveryStereoKeyKnown) {
  // config/stereo.yaml's `stereo` section holds nothing the pipeline does not read.
  const auto doc = config::load_config_file(std::string(SIGTRACK_CONFIG_DIR) + "/stereo.yaml");
  const auto c = load_stereo_config(doc.root().section("stereo"));
  for (const auto& key : doc.unknown_keys())
    EXPECT_TRUE(key.rfind("stereo", 0) != 0) << "unread: " << key;
  EXPECT_EQ(c.objects.column_statistic, ColumnStatistic::kMedian);  // paper 2, Eq. (9)
  EXPECT_EQ(c.objects.localise_at, LocaliseAt::kCentreOfGravity);   // paper 2, §3.4
  EXPECT_EQ(c.chessboard.inner_corners, cv::Size(9, 6));
}

}  // namespace
}  // namespace sigtrack::stereo

// Calibration (issue 7, "Calibration"): OpenCV's chessboard pairs (opencv-doc, 9×6 inner corners)
// calibrate with an RMS reprojection error below 1 px and rectify so that the boards' corners lie
// on the same rows in both images; the calibration file round-trips and its problems are clear
// errors; the paper's affine alignment recovers a known row warp.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../../support/temp_dir.hpp"
#include "../support/opencv_data.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/calibration.hpp"

namespace sigtrack::stereo {
namespace {

namespace fs = std::filesystem;

std::vector<ImagePair> opencv_chessboards() {
  auto files = read_image_list(testing::opencv_data_file("stereo_calib.xml"));
  for (auto& [l, r] : files) {
    l = testing::opencv_data_file(l.filename().string());
    r = testing::opencv_data_file(r.filename().string());
  }
  return load_image_pairs(files);
}

// One calibration for the tests that need it (a few seconds of Levenberg–Marquardt).
const ChessboardResult& calibrated() {
  static const ChessboardResult result = [] {
    ChessboardOptions o;  // 9×6 (OpenCV's boards), 25 mm squares
    return calibrate_chessboard(opencv_chessboards(), o);
  }();
  return result;
}

TEST(Chessboard, OpenCVSamplePairsCalibrateBelowOnePixelRms) {
  const auto& r = calibrated();
  fmt::print(
      "stereo RMS reprojection error {:.4f} px over {} pairs (left alone {:.4f}, right "
      "{:.4f}); baseline {:.4f} m for 25 mm squares\n",
      r.calibration.rms_reprojection_px, r.used.size(), r.rms_left_px, r.rms_right_px,
      r.calibration.rectified_rig().rig.baseline_m());
  // opencv-doc ships 13 pairs (01..14 without 10), the board visible in both images of each.
  EXPECT_EQ(r.used.size(), 13U);
  EXPECT_TRUE(r.skipped.empty());
  EXPECT_GT(r.calibration.rms_reprojection_px, 0.0);
  EXPECT_LT(r.calibration.rms_reprojection_px, 1.0);  // the bar
  EXPECT_EQ(r.calibration.image_size, cv::Size(640, 480));
  // The right camera is to the right of the left one: T_x < 0 in OpenCV's convention.
  EXPECT_LT(r.calibration.T.at<double>(0), 0.0);
}

TEST(Chessboard, RectifiedPairsPutEachCornerOnTheSameRowInBothImages) {
  const auto& r = calibrated();
  const Rectifier rect(r.calibration);
  double sum_sq = 0.0, worst = 0.0;
  std::size_t n = 0;
  for (const auto& p : opencv_chessboards()) {
    cv::Mat l, rr;
    rect.rectify(p.left, p.right, l, rr);
    std::vector<cv::Point2f> cl, cr;
    if (!cv::findChessboardCorners(l, {9, 6}, cl) || !cv::findChessboardCorners(rr, {9, 6}, cr))
      continue;  // alpha 0 crops the rectified view: a board near the edge may be cut
    cv::cornerSubPix(l, cl, {11, 11}, {-1, -1},
                     {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01});
    cv::cornerSubPix(rr, cr, {11, 11}, {-1, -1},
                     {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01});
    for (std::size_t i = 0; i < cl.size(); ++i) {
      const double dv = cl[i].y - cr[i].y;
      sum_sq += dv * dv;
      worst = std::max(worst, std::abs(dv));
      ++n;
    }
  }
  ASSERT_GT(n, 54U * 8U) << "the board was found in fewer than 8 rectified pairs";
  const double rms = std::sqrt(sum_sq / static_cast<double>(n));
  fmt::print("rectified row error over {} corners: RMS {:.3f} px, worst {:.3f} px\n", n, rms,
             worst);
  // Rectification is the calibration's promise: rows agree to about its reprojection error.
  EXPECT_LT(rms, 1.0);
  EXPECT_LT(worst, 3.0);
}

TEST(Chessboard, TooFewBoardsIsAnError) {
  auto pairs = opencv_chessboards();
  pairs.resize(2);
  EXPECT_THROW(calibrate_chessboard(pairs, ChessboardOptions{}), std::runtime_error);
  // A board of another size is found in none: every pair is skipped, with the reason.
  ChessboardOptions other;
  other.inner_corners = {7, 5};
  auto few = opencv_chessboards();
  few.resize(3);
  try {
    calibrate_chessboard(few, other);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("7x5"), std::string::npos) << e.what();
  }
}

TEST(Chessboard, PairsOfDifferentSizesAreRefused) {
  auto pairs = opencv_chessboards();
  pairs.resize(3);
  cv::resize(pairs[1].right, pairs[1].right, {320, 240});
  try {
    calibrate_chessboard(pairs, ChessboardOptions{});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

TEST(CalibrationFile, RoundTripsEveryModel) {
  sigtrack::testing::TempDir dir("stereo-cal");
  const auto& c = calibrated().calibration;
  write_calibration_file(dir / "board.yaml", c);
  const auto back = read_calibration_file(dir / "board.yaml");
  EXPECT_EQ(back.model, CalibrationModel::kChessboard);
  EXPECT_EQ(back.image_size, c.image_size);
  for (const auto& [a, b] : std::vector<std::pair<cv::Mat, cv::Mat>>{{c.K1, back.K1},
                                                                     {c.D1, back.D1},
                                                                     {c.K2, back.K2},
                                                                     {c.D2, back.D2},
                                                                     {c.R, back.R},
                                                                     {c.T, back.T},
                                                                     {c.R1, back.R1},
                                                                     {c.R2, back.R2},
                                                                     {c.P1, back.P1},
                                                                     {c.P2, back.P2}})
    EXPECT_LT(cv::norm(a.reshape(1, 1), b.reshape(1, 1), cv::NORM_INF), 1e-12);
  EXPECT_DOUBLE_EQ(back.rms_reprojection_px, c.rms_reprojection_px);
  EXPECT_DOUBLE_EQ(back.rectified_rig().rig.baseline_m(), c.rectified_rig().rig.baseline_m());

  auto affine = ideal_calibration({640, 480}, 60.0, 0.12);
  affine.model = CalibrationModel::kAffine;
  affine.affine_right = cv::Matx23d(1, 0, 0, 0.001, 0.999, -2.5);
  affine.left_camera_in_body_m = geometry::Point3{0.01, 0.05, -0.02};
  write_calibration_file(dir / "affine.yaml", affine);
  const auto a = read_calibration_file(dir / "affine.yaml");
  EXPECT_EQ(a.model, CalibrationModel::kAffine);
  EXPECT_DOUBLE_EQ(a.affine_right(1, 2), -2.5);
  EXPECT_DOUBLE_EQ(a.fx_px, affine.fx_px);
  ASSERT_TRUE(a.left_camera_in_body_m.has_value());
  EXPECT_DOUBLE_EQ(a.left_camera_in_body_m->z_m, -0.02);
}

std::string error_of(const fs::path& p) {
  try {
    read_calibration_file(p);
  } catch (const CalibrationError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationFile, ProblemsAreErrorsNamingTheFileAndWhat) {
  sigtrack::testing::TempDir dir("stereo-cal");
  const auto missing = dir / "nowhere.yaml";
  EXPECT_NE(error_of(missing).find(missing.string()), std::string::npos) << error_of(missing);
  EXPECT_NE(error_of(missing).find("does not exist"), std::string::npos);

  const auto junk = dir.write("junk.yaml", "this: [is: not\n");
  EXPECT_NE(error_of(junk).find(junk.string()), std::string::npos) << error_of(junk);

  const auto no_model = dir.write("no_model.yaml", "%YAML:1.0\n---\nimage_width: 640\n");
  EXPECT_NE(error_of(no_model).find("model"), std::string::npos) << error_of(no_model);

  // A chessboard file without K1.
  const auto& c = calibrated().calibration;
  write_calibration_file(dir / "full.yaml", c);
  std::ifstream in(dir / "full.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto k1 = text.find("K1:");
  const auto d1 = text.find("D1:");
  text.erase(k1, d1 - k1);
  const auto no_k1 = dir.write("no_k1.yaml", text);
  EXPECT_NE(error_of(no_k1).find("'K1'"), std::string::npos) << error_of(no_k1);

  // Left and right swapped: P2 puts the right camera on the left.
  auto swapped = c;
  swapped.P2 = c.P2.clone();
  swapped.P2.at<double>(0, 3) = -swapped.P2.at<double>(0, 3);
  write_calibration_file(dir / "swapped.yaml", swapped);
  EXPECT_NE(error_of(dir / "swapped.yaml").find("swapped"), std::string::npos)
      << error_of(dir / "swapped.yaml");
}

TEST(Affine, RecoversAKnownRowWarpOfTheRightImage) {
  // The aloe pair is rectified; warp its right image so its rows drift by 3 px plus 0.4 % of u
  // (a slightly tilted, shifted camera). The alignment must undo it: v = v' − 0.004·u − 3.
  const cv::Mat left = cv::imread(testing::opencv_data_file("aloeL.jpg"), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(testing::opencv_data_file("aloeR.jpg"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(left.empty() || right.empty());
  const cv::Matx23d warp(1, 0, 0, 0.004, 1, 3);
  cv::Mat bent;
  cv::warpAffine(right, bent, warp, right.size());
  const auto a = estimate_affine_alignment(left, bent);
  fmt::print("affine: {} matches, {} inliers, row RMS {:.3f} px, [{:.5f} {:.5f} {:.3f}]\n",
             a.matches, a.inliers, a.rms_row_error_px, a.affine_right(1, 0), a.affine_right(1, 1),
             a.affine_right(1, 2));
  EXPECT_GE(a.inliers, 100U);
  // The corrected row at the image's corners within 0.5 px of the true one (ORB keypoints are
  // located to about a pixel; RANSAC's inliers average that down).
  for (const cv::Point2d p :
       {cv::Point2d(0, 0), cv::Point2d(1281, 0), cv::Point2d(0, 1109), cv::Point2d(1281, 1109)}) {
    const double bent_v = 0.004 * p.x + p.y + 3.0;
    const double v =
        a.affine_right(1, 0) * p.x + a.affine_right(1, 1) * bent_v + a.affine_right(1, 2);
    EXPECT_NEAR(v, p.y, 0.5) << p;
  }
  // The column is kept (the disparity is the scene's).
  EXPECT_DOUBLE_EQ(a.affine_right(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(a.affine_right(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(a.affine_right(0, 2), 0.0);
}

TEST(Rectifier, RefusesImagesOfAnotherSizeAndPassesIdealPairsThrough) {
  const Rectifier ideal(ideal_calibration({640, 480}, 60.0, 0.12));
  const cv::Mat l(480, 640, CV_8U, cv::Scalar(1)), r(480, 640, CV_8U, cv::Scalar(2));
  cv::Mat lo, ro;
  ideal.rectify(l, r, lo, ro);
  EXPECT_EQ(lo.data, l.data);  // no copy, no resampling
  EXPECT_EQ(ro.data, r.data);
  try {
    ideal.rectify(cv::Mat(240, 320, CV_8U), cv::Mat(240, 320, CV_8U), lo, ro);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ideal.rectify(l, cv::Mat(240, 320, CV_8U), lo, ro), std::invalid_argument);
  // f from the field of view: (640 / 2) / tan(30°) = 554.26 px; body origin half the baseline
  // to the right of the left camera.
  EXPECT_NEAR(ideal.rig().camera().fx_px(), 320.0 / std::tan(geometry::deg_to_rad(30.0)), 1e-9);
  EXPECT_DOUBLE_EQ(ideal.rig().left_camera_in_body_m.y_m, 0.06);
}

TEST(RigConfig, AnAffineRowWarpInTheConfigMakesTheAffineModel) {
  const auto doc = config::load_config_string(
      "rig: {hfov_deg: 50, baseline_m: 0.1, affine_right: [1, 0, 0, 0, 1, -1.5]}", "t.yaml");
  const auto rig = load_rig_config(doc.root().section("rig"));
  const auto c = fallback_calibration(rig, {320, 240});
  EXPECT_EQ(c.model, CalibrationModel::kAffine);
  EXPECT_DOUBLE_EQ(c.affine_right(1, 2), -1.5);
  EXPECT_EQ(fallback_calibration(RigConfig{}, {320, 240}).model, CalibrationModel::kIdeal);
  const auto bad = config::load_config_string("rig: {affine_right: [1, 0, 0]}", "t.yaml");
  EXPECT_THROW(load_rig_config(bad.root().section("rig")), config::ConfigError);
}

}  // namespace
}  // namespace sigtrack::stereo

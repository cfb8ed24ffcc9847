// Face localization against hand-computed rays: the uncalibrated pinhole (hfov 60 deg), an
// intrinsics file (with lens distortion applied by OpenCV's own projectPoints), scaled
// intrinsics, and paper 2 Eq. (4) as printed.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_localizer.hpp"
#include "temp_dir.hpp"

namespace sigtrack::vision {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A box of height h (and width h / 1.2) centred at (u, v).
cv::Rect2f box_at(double u, double v, double h) {
  const double w = h / 1.2;
  return cv::Rect2f(static_cast<float>(u - w / 2), static_cast<float>(v - h / 2),
                    static_cast<float>(w), static_cast<float>(h));
}

TEST(PinholeLocalization, UncalibratedCameraFromTheFieldOfView) {
  LocalizationConfig cfg;  // pinhole, hfov 60, box height, 0.16 m
  const FaceLocalizer loc(cfg, cv::Size(640, 480));
  const double f = 320.0 / std::tan(30 * kDeg);  // 554.256 px
  EXPECT_NEAR(loc.camera().fx_px(), f, 1e-9);
  // A face 20 deg to the left at depth 2 m: u = cx - f tan 20, height f 0.16 / 2.
  const auto a = loc.locate(box_at(320 - f * std::tan(20 * kDeg), 240, f * 0.16 / 2));
  EXPECT_NEAR(a.azimuth_deg, 20.0, 1e-3);  // float boxes: ~1e-5 px
  EXPECT_NEAR(a.elevation_deg, 0.0, 1e-3);
  EXPECT_NEAR(a.distance_m, 2.0 / std::cos(20 * kDeg), 1e-4) << "horizontal distance on the ray";
  // 10 deg up, straight ahead, 1.5 m.
  const auto b = loc.locate(box_at(320, 240 - f * std::tan(10 * kDeg), f * 0.16 / 1.5));
  EXPECT_NEAR(b.azimuth_deg, 0.0, 1e-3);
  EXPECT_NEAR(b.elevation_deg, 10.0, 1e-3);
  EXPECT_NEAR(b.distance_m, 1.5, 1e-4);
  // Right of the image centre is negative azimuth (REP 103).
  EXPECT_LT(loc.locate(box_at(500, 240, 50)).azimuth_deg, 0.0);
  // r = C1 / w: half the size, twice as far.
  EXPECT_NEAR(loc.locate(box_at(320, 240, 40)).distance_m,
              2 * loc.locate(box_at(320, 240, 80)).distance_m, 1e-9);
}

TEST(PinholeLocalization, BoxWidthWhenAskedFor) {
  LocalizationConfig cfg;
  cfg.size_measure = FaceSizeMeasure::kBoxWidth;
  cfg.nominal_face_size_m = 0.14;
  const FaceLocalizer loc(cfg, cv::Size(640, 480));
  const double f = loc.camera().fx_px();
  const cv::Rect2f box(300, 200, static_cast<float>(f * 0.14 / 2.5), 10);
  EXPECT_NEAR(loc.locate(box).distance_m, 2.5 * std::hypot(1.0, (320 - 300 - box.width / 2) / f),
              1e-4);
}

void write_intrinsics(const std::filesystem::path& p, bool distortion) {
  cv::FileStorage fs(p.string(), cv::FileStorage::WRITE);
  fs << "image_width" << 640 << "image_height" << 480;
  const cv::Mat k = (cv::Mat_<double>(3, 3) << 800, 0, 330, 0, 790, 235, 0, 0, 1);
  fs << "camera_matrix" << k;
  if (distortion) {
    const cv::Mat d = (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0, 0, 0);
    fs << "distortion_coefficients" << d;
  }
}

TEST(PinholeLocalization, IntrinsicsFileWithLensDistortion) {
  sigtrack::testing::TempDir dir("face-intrinsics");
  write_intrinsics(dir / "cam.yaml", true);
  const auto k = read_intrinsics_file(dir / "cam.yaml");
  EXPECT_DOUBLE_EQ(k.fx_px, 800);
  EXPECT_DOUBLE_EQ(k.cy_px, 235);
  ASSERT_EQ(k.distortion.size(), 5u);
  // A face at body (x 2, y 0.5, z 0.3) m: OpenCV's camera frame is (-y, -z, x).
  const std::vector<cv::Point3d> p{{-0.5, -0.3, 2.0}};
  std::vector<cv::Point2d> px;
  const cv::Mat camera = (cv::Mat_<double>(3, 3) << 800, 0, 330, 0, 790, 235, 0, 0, 1);
  cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera, cv::Mat(k.distortion), px);
  EXPECT_GT(std::abs(px[0].x - (330 - 800 * 0.25)), 1.0) << "the distortion moves the pixel";
  LocalizationConfig cfg;
  const FaceLocalizer loc(cfg, cv::Size(640, 480), k);
  const auto l = loc.locate(box_at(px[0].x, px[0].y, 790 * 0.16 / 2.0));
  // The ray of the undistorted pixel: atan2(y, x), atan2(z, hypot(x, y)). 0.01 deg: OpenCV
  // undistorts iteratively.
  EXPECT_NEAR(l.azimuth_deg, std::atan2(0.5, 2.0) / kDeg, 0.01);
  EXPECT_NEAR(l.elevation_deg, std::atan2(0.3, std::hypot(2.0, 0.5)) / kDeg, 0.01);
  EXPECT_NEAR(l.distance_m, std::hypot(2.0, 0.5), 0.005);
}

TEST(PinholeLocalization, IntrinsicsAreScaledToTheFrameSize) {
  sigtrack::testing::TempDir dir("face-intrinsics");
  write_intrinsics(dir / "cam.yml", false);
  const auto k = read_intrinsics_file(dir / "cam.yml");
  LocalizationConfig cfg;
  const FaceLocalizer half(cfg, cv::Size(320, 240), k);
  EXPECT_DOUBLE_EQ(half.camera().fx_px(), 400);
  EXPECT_DOUBLE_EQ(half.camera().cx_px(), 165);
  // The same ray: body (2, 0.5, 0.3) at u = 165 - 400 * 0.25, v = 117.5 - 395 * 0.15.
  const auto l = half.locate(box_at(65, 117.5 - 395 * 0.15, 395 * 0.16 / 2.0));
  EXPECT_NEAR(l.azimuth_deg, std::atan2(0.5, 2.0) / kDeg, 1e-3);
  EXPECT_NEAR(l.distance_m, std::hypot(2.0, 0.5), 1e-4);
  EXPECT_THROW(FaceLocalizer(cfg, cv::Size(640, 360), k), std::invalid_argument)
      << "another aspect ratio needs another calibration";
}

TEST(IntrinsicsFile, ErrorsNameTheFileAndWhatIsMissing) {
  sigtrack::testing::TempDir dir("face-intrinsics");
  {
    cv::FileStorage fs((dir / "bad.yaml").string(), cv::FileStorage::WRITE);
    fs << "image_width" << 640;
  }
  try {
    (void)read_intrinsics_file(dir / "bad.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("camera_matrix"));
  }
  EXPECT_THROW((void)read_intrinsics_file(dir / "none.yaml"), std::runtime_error);
  dir.write("junk.yaml", "this: [is not: an opencv file");
  EXPECT_THROW((void)read_intrinsics_file(dir / "junk.yaml"), std::runtime_error);
}

TEST(PaperEq4, AsPrinted) {
  LocalizationConfig cfg;
  cfg.model = LocalizationModel::kPaperEq4;
  cfg.size_measure = FaceSizeMeasure::kBoxWidth;
  cfg.c1_px_m = 100.0;
  cfg.c2_px_per_m = 300.0;
  const FaceLocalizer loc(cfg, cv::Size(640, 480));
  // w = 50 px at (x, y) = (400, 180): r = 100 / 50 = 2 m, theta = asin(80 / 600) to the image's
  // right (negative here), phi = asin(60 / 600).
  const auto l = loc.locate(cv::Rect2f(375, 150, 50, 60));
  EXPECT_NEAR(l.distance_m, 2.0, 1e-12);
  EXPECT_NEAR(l.azimuth_deg, -std::asin(80.0 / 600.0) / kDeg, 1e-9);
  EXPECT_NEAR(l.elevation_deg, std::asin(60.0 / 600.0) / kDeg, 1e-9);
  // Unset constants come from the field of view: C1 = f S, C2 = f / r_ref.
  LocalizationConfig derived;
  derived.model = LocalizationModel::kPaperEq4;
  const FaceLocalizer d(derived, cv::Size(640, 480));
  const double f = 320.0 / std::tan(30 * kDeg);
  EXPECT_NEAR(d.c1_px_m(), f * 0.16, 1e-9);
  EXPECT_NEAR(d.c2_px_per_m(), f / 1.5, 1e-9);
  // At r = r_ref the printed equation and the pinhole agree to first order (small angles).
  const auto near = d.locate(box_at(320 - f * std::tan(5 * kDeg), 240, f * 0.16 / 1.5));
  EXPECT_NEAR(near.azimuth_deg, 5.0, 0.05);
}

TEST(LocalizationConfig, ReadsItsSection) {
  auto doc = config::ConfigDocument::from_string(R"(
localization:
  model: paper_eq4
  hfov_deg: 70
  face_size_from: box_width
  nominal_face_size_m: 0.15
  paper_eq4: {c1_px_m: 80, c2_px_per_m: ~, reference_distance_m: 2}
)",
                                                 "face.yaml");
  const auto cfg = load_localization_config(doc.root().section("localization"));
  EXPECT_EQ(cfg.model, LocalizationModel::kPaperEq4);
  EXPECT_EQ(cfg.size_measure, FaceSizeMeasure::kBoxWidth);
  EXPECT_DOUBLE_EQ(*cfg.c1_px_m, 80);
  EXPECT_FALSE(cfg.c2_px_per_m.has_value());
  EXPECT_FALSE(cfg.intrinsics_file.has_value());
  EXPECT_NO_THROW(doc.check_all_keys_used());
  auto bad = config::ConfigDocument::from_string("localization:\n  model: fisheye\n", "face.yaml");
  EXPECT_THROW((void)load_localization_config(bad.root().section("localization")),
               config::ConfigError);
}

}  // namespace
}  // namespace sigtrack::vision

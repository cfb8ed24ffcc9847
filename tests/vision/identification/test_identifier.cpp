// P_v of Eq. (4)/(5) against hand and table values, the eye alignment against hand-placed
// points, and identification (n-best, unknown) on synthetic people.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_identifier.hpp"

namespace sigtrack::vision {
namespace {

using ::testing::HasSubstr;

TEST(PV, IsTheChiSquareSurvivalOfTheSquaredDistance) {
  // L = 2: Q(1, x) = exp(-x), so d^2 = 2 gives e^-1.
  EXPECT_NEAR(p_v(2.0, 2), std::exp(-1.0), 1e-12);
  // L = 1: Q(1/2, d^2/2) = erfc(d / sqrt 2); d = 1.959964 is the two-sided 5 % point.
  EXPECT_NEAR(p_v(1.959964 * 1.959964, 1), 0.05, 1e-6);
  // L = 4: the chi-square table's 95 % quantile is 9.487729.
  EXPECT_NEAR(p_v(9.487729, 4), 0.05, 1e-6);
  // L = 10: 18.307038.
  EXPECT_NEAR(p_v(18.307038, 10), 0.05, 1e-6);
  EXPECT_DOUBLE_EQ(p_v(0.0, 5), 1.0) << "a face on its class centre";
  EXPECT_DOUBLE_EQ(p_v(1.0, 0), 0.0) << "no degrees of freedom: nothing matches at d > 0";
  double previous = 1.0;
  for (double d2 = 0.5; d2 < 100; d2 *= 1.5) {
    const double p = p_v(d2, 6);
    EXPECT_LT(p, previous) << "P_v falls as the distance grows";
    previous = p;
  }
}

// Where the bright blobs of a crop are: the centroids of its left and right halves.
std::pair<cv::Point2d, cv::Point2d> blob_centres(const cv::Mat& crop) {
  cv::Point2d c[2];
  double w[2] = {0, 0};
  for (int y = 0; y < crop.rows; ++y) {
    for (int x = 0; x < crop.cols; ++x) {
      const double v = crop.at<uchar>(y, x);
      if (v < 40) continue;
      const int side = x < crop.cols / 2 ? 0 : 1;
      c[side] += cv::Point2d(x, y) * v;
      w[side] += v;
    }
  }
  return {c[0] / w[0], c[1] / w[1]};
}

void expect_eyes_in_place(const cv::Mat& image, const EyePair& eyes, const CropConfig& cfg) {
  const cv::Mat crop = align_face(image, eyes, cfg);
  ASSERT_EQ(crop.cols, cfg.width_px);
  ASSERT_EQ(crop.rows, cfg.height_px);
  ASSERT_EQ(crop.type(), CV_8UC1);
  const auto [l, r] = blob_centres(crop);
  // Where the configuration puts them: (1/2 -+ eye_distance/2) of the width, eye_row of the
  // height. 0.6 px: the blobs are resampled (bilinear), their centroids move by sub-pixels.
  EXPECT_NEAR(l.x, cfg.width_px * (0.5 - cfg.eye_distance / 2), 0.6);
  EXPECT_NEAR(r.x, cfg.width_px * (0.5 + cfg.eye_distance / 2), 0.6);
  EXPECT_NEAR(l.y, cfg.height_px * cfg.eye_row, 0.6);
  EXPECT_NEAR(r.y, cfg.height_px * cfg.eye_row, 0.6);
}

TEST(AlignFace, PutsTheEyesWhereTheConfigurationSays) {
  CropConfig cfg;
  // Tilted eyes 61 px apart (the crop shrinks them to 16.6 px, the pre-scaling path).
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar::all(0));
  const EyePair tilted{{100.0f, 100.0f}, {160.0f, 111.0f}};
  cv::circle(image, cv::Point(100, 100), 5, cv::Scalar::all(255), cv::FILLED);
  cv::circle(image, cv::Point(160, 111), 5, cv::Scalar::all(255), cv::FILLED);
  expect_eyes_in_place(image, tilted, cfg);
  // Eyes 10 px apart: the crop enlarges them (the direct warp).
  cv::Mat small(60, 60, CV_8UC1, cv::Scalar::all(0));
  const EyePair close{{25.0f, 30.0f}, {35.0f, 28.0f}};
  cv::circle(small, cv::Point(25, 30), 1, cv::Scalar::all(255), cv::FILLED);
  cv::circle(small, cv::Point(35, 28), 1, cv::Scalar::all(255), cv::FILLED);
  expect_eyes_in_place(small, close, cfg);
  EXPECT_THROW((void)align_face(image, EyePair{{5, 5}, {5, 5}}, cfg), std::invalid_argument);
}

TEST(EnrolmentVectors, AreTheCropAndItsVirtualSamplesNormalised) {
  IdentificationConfig cfg;
  cv::Mat crop(cfg.crop.height_px, cfg.crop.width_px, CV_8UC1);
  cv::randu(crop, 0, 255);
  const Eigen::MatrixXd v = enrolment_vectors(crop, cfg);
  EXPECT_EQ(v.cols(), 5) << "the crop, rotated +-, scaled +-";
  for (int i = 0; i < v.cols(); ++i) {
    EXPECT_NEAR(v.col(i).mean(), 0.0, 1e-12);
    EXPECT_NEAR(v.col(i).norm(), 1.0, 1e-12);
  }
  EXPECT_GT((v.col(0) - v.col(1)).norm(), 0.1) << "a virtual sample differs from the crop";
  cfg.virtual_samples = {0.0, 0.0};
  EXPECT_EQ(enrolment_vectors(crop, cfg).cols(), 1);
  EXPECT_THROW((void)crop_vector(cv::Mat(10, 10, CV_8UC1), cfg.crop), std::invalid_argument);
}

// A synthetic person: a fixed random texture; their "photos" add noise.
cv::Mat photo(const cv::Mat& person, std::mt19937& rng, double noise) {
  cv::Mat n(person.size(), CV_32F);
  cv::randn(n, 0.0, noise);
  cv::Mat f;
  person.convertTo(f, CV_32F);
  f += n;
  cv::Mat out;
  f.convertTo(out, CV_8U);
  (void)rng;
  return out;
}

TEST(FaceIdentifier, NamesTheNearestPeopleAndRejectsStrangers) {
  IdentificationConfig cfg;
  cfg.virtual_samples = {0.0, 0.0};
  cfg.n_best = 3;
  cv::setRNGSeed(7);
  std::mt19937 rng(7);
  std::vector<cv::Mat> people;
  for (int i = 0; i < 4; ++i) {
    cv::Mat p(cfg.crop.height_px, cfg.crop.width_px, CV_8UC1);
    cv::randu(p, 40, 215);
    cv::GaussianBlur(p, p, cv::Size(5, 5), 1.5);  // texture at the scale of facial features
    people.push_back(p);
  }
  FaceIdentifier id(cfg);
  EXPECT_TRUE(id.identify(people[0]).unknown) << "nobody enrolled";
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < 4; ++i) id.enroll("p" + std::to_string(i), photo(people[i], rng, 12));
  }
  EXPECT_EQ(id.registered_faces(), 4u);
  for (int i = 0; i < 4; ++i) {
    const auto r = id.identify(photo(people[i], rng, 12));
    ASSERT_EQ(r.best.size(), 3u) << "n_best";
    EXPECT_EQ(r.best[0].name, "p" + std::to_string(i));
    EXPECT_FALSE(r.unknown);
    EXPECT_EQ(r.degrees_of_freedom, 4) << "paper: L = the number of registered faces";
    EXPECT_LE(r.best[0].distance, r.best[1].distance);
    EXPECT_GE(r.best[0].p_v, r.best[1].p_v);
    EXPECT_NEAR(r.best[1].p_v, p_v(r.best[1].distance * r.best[1].distance, 4), 1e-12);
  }
  cv::Mat stranger(cfg.crop.height_px, cfg.crop.width_px, CV_8UC1);
  cv::randu(stranger, 40, 215);
  cv::GaussianBlur(stranger, stranger, cv::Size(5, 5), 1.5);
  const auto r = id.identify(stranger);
  EXPECT_TRUE(r.unknown) << "best P_v " << r.best[0].p_v;
  EXPECT_LT(r.best[0].p_v, cfg.unknown_below_p_v);

  cfg.degrees_of_freedom = DegreesOfFreedom::kDiscriminantDimensions;
  FaceIdentifier id2(cfg);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) id2.enroll("p" + std::to_string(i), photo(people[i], rng, 12));
  }
  EXPECT_EQ(id2.identify(people[0]).degrees_of_freedom, 3) << "C - 1";
}

TEST(IdentificationConfig, ReadsItsSectionAndRefusesContradictions) {
  auto doc = config::ConfigDocument::from_string(R"(
identification:
  crop: {width_px: 40, height_px: 48, eye_distance: 0.4, eye_row: 0.4, equalize_histogram: false}
  virtual_samples: {rotation_deg: 5, scale: 0.05}
  online_lda: {max_pca_components: 50, max_basis_vectors: 80, min_within_class_fraction: 0.1}
  degrees_of_freedom: discriminant_dimensions
  unknown_below_p_v: 0.05
)",
                                                 "face.yaml");
  const auto cfg = load_identification_config(doc.root().section("identification"));
  EXPECT_EQ(cfg.crop.width_px, 40);
  EXPECT_FALSE(cfg.crop.equalize_histogram);
  EXPECT_DOUBLE_EQ(cfg.virtual_samples.scale, 0.05);
  EXPECT_EQ(cfg.lda.max_basis_vectors, 80);
  EXPECT_EQ(cfg.degrees_of_freedom, DegreesOfFreedom::kDiscriminantDimensions);
  EXPECT_NO_THROW(doc.check_all_keys_used());

  auto bad = config::ConfigDocument::from_string(
      "identification:\n  online_lda: {max_pca_components: 50, max_basis_vectors: 20}\n",
      "face.yaml");
  try {
    (void)load_identification_config(bad.root().section("identification"));
    FAIL() << "max_basis_vectors < max_pca_components accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("identification.online_lda.max_basis_vectors"));
    EXPECT_EQ(e.line(), 2);
  }
}

}  // namespace
}  // namespace sigtrack::vision

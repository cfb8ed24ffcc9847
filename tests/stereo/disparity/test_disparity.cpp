// The disparity map (paper 2, Eq. 8): on the aloe pair against its ground truth (Middlebury 2006,
// shipped by opencv-doc), no worse than OpenCV's StereoSGBM with default parameters; on hand-made
// pairs of known shift; invalid and low-texture pixels masked; bad input refused.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../support/opencv_data.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/disparity.hpp"

#ifndef SIGTRACK_CONFIG_DIR
#error "SIGTRACK_CONFIG_DIR must name the source tree's config/"
#endif

namespace sigtrack::stereo {
namespace {

DisparityConfig configured(const std::string& algorithm,
                           const std::vector<config::Override>& more = {}) {
  auto doc = config::load_config_file(std::string(SIGTRACK_CONFIG_DIR) + "/stereo.yaml");
  doc.apply_override("stereo.disparity.algorithm", algorithm);
  doc.apply_overrides(more);
  return load_disparity_config(doc.root().section("stereo").section("disparity"));
}

struct Score {
  double bad_rate = 0.0;  // |d − truth| > 1 px or no value, over pixels with a truth
  double density = 0.0;   // pixels with a value, over pixels with a truth
};

// aloeGT.png: 8-bit disparities in pixels of the full-size pair, 0 = unknown.
Score score(const cv::Mat& disparity_px, const cv::Mat& truth) {
  std::size_t n = 0, bad = 0, valid = 0;
  for (int v = 0; v < truth.rows; ++v)
    for (int u = 0; u < truth.cols; ++u) {
      const int t = truth.at<std::uint8_t>(v, u);
      if (t == 0) continue;
      ++n;
      const float d = disparity_px.at<float>(v, u);
      if (std::isnan(d)) {
        ++bad;  // a pixel without a value counts as bad (Middlebury's "all" with no filling)
        continue;
      }
      ++valid;
      if (std::abs(d - static_cast<float>(t)) > 1.0F) ++bad;
    }
  return {static_cast<double>(bad) / static_cast<double>(n),
          static_cast<double>(valid) / static_cast<double>(n)};
}

// OpenCV's CV_16S fixed point → pixels, NaN below min_disparity (its "invalid").
cv::Mat to_pixels(const cv::Mat& fixed, int min_disparity) {
  cv::Mat out(fixed.size(), CV_32F);
  for (int v = 0; v < fixed.rows; ++v)
    for (int u = 0; u < fixed.cols; ++u) {
      const int x = fixed.at<std::int16_t>(v, u);
      out.at<float>(v, u) = x < min_disparity * 16 ? std::nanf("") : static_cast<float>(x) / 16.0F;
    }
  return out;
}

TEST(AloePair, BadPixelRateAt1PxIsNoWorseThanDefaultStereoSGBM) {
  const cv::Mat left = cv::imread(testing::opencv_data_file("aloeL.jpg"), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(testing::opencv_data_file("aloeR.jpg"), cv::IMREAD_GRAYSCALE);
  const cv::Mat truth = cv::imread(testing::opencv_data_file("aloeGT.png"), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(left.empty() || right.empty() || truth.empty());
  ASSERT_EQ(truth.type(), CV_8UC1);
  ASSERT_EQ(left.size(), truth.size());
  // The full-size pair's disparities reach 211 px (the truth's maximum): the search range is
  // that rounded up to OpenCV's multiple of 16, for every matcher compared.
  double max_truth = 0.0;
  cv::minMaxLoc(truth, nullptr, &max_truth);
  const int num_disparities = (static_cast<int>(max_truth) / 16 + 1) * 16;
  ASSERT_EQ(num_disparities, 224);

  // OpenCV's StereoSGBM with default parameters: as created (16 disparities, which cannot reach
  // the aloe's), and with only the search range set.
  cv::Mat fixed;
  cv::StereoSGBM::create()->compute(left, right, fixed);
  const Score sgbm_as_created = score(to_pixels(fixed, 0), truth);
  cv::StereoSGBM::create(0, num_disparities)->compute(left, right, fixed);
  const Score sgbm_default = score(to_pixels(fixed, 0), truth);
  fmt::print("aloe, bad pixels at 1 px (no value counts as bad):\n");
  fmt::print("  StereoSGBM as created (16 disparities):   {:.3f} (density {:.3f})\n",
             sgbm_as_created.bad_rate, sgbm_as_created.density);
  fmt::print("  StereoSGBM defaults, {} disparities:     {:.3f} (density {:.3f})\n",
             num_disparities, sgbm_default.bad_rate, sgbm_default.density);

  for (const std::string algorithm : {"bm", "sgbm"}) {
    DisparityMatcher m(configured(
        algorithm, {{"stereo.disparity.num_disparities", std::to_string(num_disparities)}}));
    const Score ours = score(m.compute(left, right), truth);
    fmt::print("  ours ({}, config/stereo.yaml):            {:.3f} (density {:.3f})\n", algorithm,
               ours.bad_rate, ours.density);
    // The bar: no worse than StereoSGBM with its defaults on the same pair (and range).
    EXPECT_LE(ours.bad_rate, sgbm_default.bad_rate) << algorithm;
    EXPECT_LE(ours.bad_rate, sgbm_as_created.bad_rate) << algorithm;
  }
}

// A random texture and the same texture shifted left by `shift` pixels: the disparity is
// `shift` everywhere the shifted image has content.
std::pair<cv::Mat, cv::Mat> shifted_pair(int w, int h, int shift, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat small(h / 2, (w + shift) / 2, CV_8U);
  rng.fill(small, cv::RNG::UNIFORM, 0, 256);
  cv::Mat scene;
  cv::resize(small, scene, {w + shift, h}, 0, 0, cv::INTER_LINEAR);
  // A scene column c is at u_l = c in the left view (columns [0, w)) and at u_r = c − shift in
  // the right view (columns [shift, shift + w)): d = u_l − u_r = shift.
  cv::Mat left = scene.colRange(0, w).clone();
  cv::Mat right = scene.colRange(shift, shift + w).clone();
  return {left, right};
}

TEST(HandMadePairs, AConstantShiftIsFoundToAQuarterOfAPixel) {
  const int shift = 12;
  const auto [left, right] = shifted_pair(320, 240, shift, 3);
  for (const std::string algorithm : {"bm", "sgbm"}) {
    DisparityMatcher m(configured(algorithm));
    const cv::Mat d = m.compute(left, right);
    // Columns beyond the search range (num_disparities) from the left edge, away from borders.
    const cv::Mat inner = d(cv::Range(20, 220), cv::Range(120, 300));
    std::vector<float> values;
    std::size_t close = 0;
    for (int v = 0; v < inner.rows; ++v)
      for (int u = 0; u < inner.cols; ++u) {
        const float x = inner.at<float>(v, u);
        if (std::isnan(x)) continue;
        values.push_back(x);
        // The matchers' sub-pixel step fits a parabola to costs that are not parabolic (sums of
        // absolute differences): a fraction of a pixel off here and there, a quarter at most
        // for nearly all.
        if (std::abs(x - shift) <= 0.25F) ++close;
      }
    ASSERT_FALSE(values.empty()) << algorithm;
    EXPECT_GT(static_cast<double>(values.size()) / static_cast<double>(inner.total()), 0.95)
        << algorithm;
    EXPECT_GT(static_cast<double>(close) / static_cast<double>(values.size()), 0.98) << algorithm;
    // The median is the shift to OpenCV's resolution (1/16 px).
    std::nth_element(values.begin(),
                     values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    EXPECT_NEAR(values[values.size() / 2], shift, 1.0 / 16.0) << algorithm;
  }
}

TEST(HandMadePairs, LowTextureAndOutOfRangePixelsAreMasked) {
  const auto [textured_left, textured_right] = shifted_pair(320, 240, 8, 5);
  cv::Mat left = textured_left.clone(), right = textured_right.clone();
  // The right third is one flat grey in both images: nothing there can be matched.
  left.colRange(220, 320).setTo(128);
  right.colRange(220, 320).setTo(128);
  for (const std::string algorithm : {"bm", "sgbm"}) {
    DisparityMatcher m(configured(algorithm));
    const cv::Mat d = m.compute(left, right);
    const int block = m.config().block_size_px();
    // Flat: every pixel whose block lies inside the flat band is masked (σ = 0 < 2).
    const cv::Mat flat = d.colRange(220 + block, 320);
    EXPECT_EQ(cv::countNonZero(flat == flat), 0) << algorithm;  // NaN ≠ NaN
    // The columns left of the search range have no disparity at all.
    const cv::Mat blind = d.colRange(0, m.config().num_disparities - 1);
    EXPECT_EQ(cv::countNonZero(blind == blind), 0) << algorithm;
    EXPECT_LT(m.valid_fraction(), 1.0 - 100.0 / 320.0);
  }
  // The mask itself: σ of a flat block is 0, of the random texture tens of grey levels.
  const cv::Mat mask = low_texture_mask(left, 5, 2.0);
  EXPECT_EQ(cv::countNonZero(mask.colRange(230, 320)), 90 * 240);
  EXPECT_EQ(cv::countNonZero(mask.colRange(0, 200)), 0);
}

TEST(BadInput, PairsOfDifferentSizesAreRefusedNamingBoth) {
  DisparityMatcher m(configured("bm"));
  const cv::Mat a(480, 640, CV_8U, cv::Scalar(0)), b(240, 320, CV_8U, cv::Scalar(0));
  try {
    m.compute(a, b);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
  EXPECT_THROW(m.compute(cv::Mat(), cv::Mat()), std::invalid_argument);
  // Narrower than the search range: no disparity could be valid.
  EXPECT_THROW(m.compute(cv::Mat(40, 80, CV_8U), cv::Mat(40, 80, CV_8U)), std::invalid_argument);
}

TEST(Config, ValuesOpenCVWouldRefuseAreConfigErrorsAtTheirLine) {
  const auto load = [](const std::string& yaml) {
    const auto doc = config::load_config_string(yaml, "test.yaml");
    return load_disparity_config(doc.root().section("disparity"));
  };
  EXPECT_EQ(load("disparity: {algorithm: sgbm}").algorithm, MatcherKind::kSemiGlobal);
  try {
    load("disparity:\n  num_disparities: 100\n");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "disparity.num_disparities");
  }
  EXPECT_THROW(load("disparity: {bm_block_size_px: 10}"), config::ConfigError);
  EXPECT_THROW(load("disparity: {algorithm: census}"), config::ConfigError);
  EXPECT_THROW(load("disparity: {sgbm_p1_per_pixel: 40, sgbm_p2_per_pixel: 32}"),
               config::ConfigError);
}

}  // namespace
}  // namespace sigtrack::stereo

#include "sigtrack/stereo/disparity.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace sigtrack::stereo {

namespace {

// OpenCV's fixed point: disparities come as 16 × pixels in CV_16S.
constexpr double kFixedPointScale = 16.0;

void to_grey(const cv::Mat& in, cv::Mat& out) {
  if (in.channels() == 1)
    out = in;
  else if (in.channels() == 3)
    cv::cvtColor(in, out, cv::COLOR_BGR2GRAY);
  else if (in.channels() == 4)
    cv::cvtColor(in, out, cv::COLOR_BGRA2GRAY);
  else
    throw std::invalid_argument(
        fmt::format("disparity: images with {} channels (expected 1 or 3)", in.channels()));
}

int sgbm_mode(SemiGlobalMode m) {
  switch (m) {
    case SemiGlobalMode::kFivePaths:
      return cv::StereoSGBM::MODE_SGBM;
    case SemiGlobalMode::kThreeWay:
      return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SemiGlobalMode::kFullEightPaths:
      return cv::StereoSGBM::MODE_HH;
  }
  return cv::StereoSGBM::MODE_SGBM;
}

}  // namespace

void DisparityConfig::validate() const {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("stereo.disparity: " + what);
  };
  if (num_disparities < 16 || num_disparities % 16 != 0)
    bad(fmt::format("num_disparities must be a positive multiple of 16, got {}", num_disparities));
  if (bm_block_size_px < 5 || bm_block_size_px > 255 || bm_block_size_px % 2 == 0)
    bad(fmt::format("bm_block_size_px must be odd and 5..255 (StereoBM), got {}",
                    bm_block_size_px));
  if (sgbm_block_size_px < 1 || sgbm_block_size_px % 2 == 0)
    bad(fmt::format("sgbm_block_size_px must be odd and positive, got {}", sgbm_block_size_px));
  if (uniqueness_ratio_percent < 0) bad("uniqueness_ratio_percent must be >= 0");
  if (speckle_window_px < 0) bad("speckle_window_px must be >= 0");
  if (speckle_range_px < 0.0) bad("speckle_range_px must be >= 0");
  if (prefilter_cap < 1 || prefilter_cap > 63) bad("prefilter_cap must be 1..63");
  if (bm_texture_threshold < 0) bad("bm_texture_threshold must be >= 0");
  if (!(sgbm_p1_per_pixel >= 0.0) || !(sgbm_p2_per_pixel > sgbm_p1_per_pixel))
    bad("sgbm_p2_per_pixel must be greater than sgbm_p1_per_pixel >= 0 (OpenCV needs P2 > P1)");
  if (!(min_texture_sigma >= 0.0)) bad("min_texture_sigma must be >= 0");
}

DisparityConfig load_disparity_config(const config::Section& s) {
  DisparityConfig c;
  const auto algorithm = s.get_choice("algorithm", "bm", {"bm", "sgbm"});
  c.algorithm = algorithm == "bm" ? MatcherKind::kBlockMatching : MatcherKind::kSemiGlobal;
  c.min_disparity_px = s.get_in_range<int>("min_disparity_px", c.min_disparity_px, -1024, 1024);
  c.num_disparities = s.get_in_range<int>("num_disparities", c.num_disparities, 16, 1024);
  if (c.num_disparities % 16 != 0)
    throw s.error("num_disparities", "expected a multiple of 16 (OpenCV's matchers)");
  c.bm_block_size_px = s.get_in_range<int>("bm_block_size_px", c.bm_block_size_px, 5, 255);
  if (c.bm_block_size_px % 2 == 0) throw s.error("bm_block_size_px", "expected an odd number");
  c.sgbm_block_size_px = s.get_in_range<int>("sgbm_block_size_px", c.sgbm_block_size_px, 1, 255);
  if (c.sgbm_block_size_px % 2 == 0) throw s.error("sgbm_block_size_px", "expected an odd number");
  c.uniqueness_ratio_percent =
      s.get_in_range<int>("uniqueness_ratio_percent", c.uniqueness_ratio_percent, 0, 100);
  c.speckle_window_px = s.get_in_range<int>("speckle_window_px", c.speckle_window_px, 0, 100000);
  c.speckle_range_px = s.get_in_range<double>("speckle_range_px", c.speckle_range_px, 0.0, 64.0);
  c.disp12_max_diff_px = s.get_in_range<int>("disp12_max_diff_px", c.disp12_max_diff_px, -1, 1024);
  c.prefilter_cap = s.get_in_range<int>("prefilter_cap", c.prefilter_cap, 1, 63);
  c.bm_texture_threshold =
      s.get_in_range<int>("bm_texture_threshold", c.bm_texture_threshold, 0, 1 << 20);
  c.sgbm_p1_per_pixel = s.get_in_range<double>("sgbm_p1_per_pixel", c.sgbm_p1_per_pixel, 0, 1e4);
  c.sgbm_p2_per_pixel = s.get_in_range<double>("sgbm_p2_per_pixel", c.sgbm_p2_per_pixel, 0, 1e5);
  if (!(c.sgbm_p2_per_pixel > c.sgbm_p1_per_pixel))
    throw s.error("sgbm_p2_per_pixel", "expected more than sgbm_p1_per_pixel (OpenCV: P2 > P1)");
  const auto mode = s.get_choice("sgbm_mode", "sgbm", {"sgbm", "sgbm_3way", "hh"});
  c.sgbm_mode = mode == "sgbm"        ? SemiGlobalMode::kFivePaths
                : mode == "sgbm_3way" ? SemiGlobalMode::kThreeWay
                                      : SemiGlobalMode::kFullEightPaths;
  c.min_texture_sigma = s.get_in_range<double>("min_texture_sigma", c.min_texture_sigma, 0, 255);
  return c;
}

std::string describe(const DisparityConfig& c) {
  return fmt::format("{} disparities {}..{} px, block {} px, texture sigma >= {}",
                     c.algorithm == MatcherKind::kBlockMatching ? "StereoBM" : "StereoSGBM",
                     c.min_disparity_px, c.max_disparity_px(), c.block_size_px(),
                     c.min_texture_sigma);
}

cv::Mat low_texture_mask(const cv::Mat& grey, int block_size_px, double min_sigma) {
  CV_Assert(grey.type() == CV_8UC1);
  cv::Mat f, mean, mean_sq;
  grey.convertTo(f, CV_32F);
  const cv::Size k(block_size_px, block_size_px);
  cv::boxFilter(f, mean, CV_32F, k, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::boxFilter(f.mul(f), mean_sq, CV_32F, k, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  // var = E[x²] − E[x]²; a pixel is low texture when var < σ².
  cv::Mat var = mean_sq - mean.mul(mean);
  cv::Mat mask;
  cv::compare(var, min_sigma * min_sigma, mask, cv::CMP_LT);
  return mask;
}

DisparityMatcher::DisparityMatcher(const DisparityConfig& config) : config_(config) {
  config_.validate();
  const auto& c = config_;
  if (c.algorithm == MatcherKind::kBlockMatching) {
    auto bm = cv::StereoBM::create(c.num_disparities, c.bm_block_size_px);
    bm->setMinDisparity(c.min_disparity_px);
    bm->setUniquenessRatio(c.uniqueness_ratio_percent);
    bm->setSpeckleWindowSize(c.speckle_window_px);
    // StereoBM filters speckles on its fixed-point map: the range is in 1/16 px there.
    bm->setSpeckleRange(static_cast<int>(std::lround(c.speckle_range_px * kFixedPointScale)));
    bm->setDisp12MaxDiff(c.disp12_max_diff_px);
    bm->setPreFilterCap(c.prefilter_cap);
    bm->setTextureThreshold(c.bm_texture_threshold);
    matcher_ = bm;
  } else {
    const int block = c.sgbm_block_size_px;
    const double area = static_cast<double>(block) * block;  // one channel
    // StereoSGBM scales its speckle range by 16 itself: whole pixels here.
    matcher_ = cv::StereoSGBM::create(
        c.min_disparity_px, c.num_disparities, block,
        static_cast<int>(std::lround(c.sgbm_p1_per_pixel * area)),
        static_cast<int>(std::lround(c.sgbm_p2_per_pixel * area)), c.disp12_max_diff_px,
        c.prefilter_cap, c.uniqueness_ratio_percent, c.speckle_window_px,
        static_cast<int>(std::lround(c.speckle_range_px)), sgbm_mode(c.sgbm_mode));
  }
}

cv::Mat DisparityMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  cv::Mat d;
  compute(left, right, d);
  return d;
}

void DisparityMatcher::compute(const cv::Mat& left, const cv::Mat& right, cv::Mat& out) {
  if (left.empty() || right.empty()) throw std::invalid_argument("disparity: an empty image");
  if (left.size() != right.size())
    throw std::invalid_argument(
        fmt::format("disparity: the left image is {}x{} but the right {}x{}", left.cols, left.rows,
                    right.cols, right.rows));
  if (left.type() != right.type() || left.depth() != CV_8U)
    throw std::invalid_argument("disparity: expected two 8-bit images of the same type");
  if (left.cols <= config_.num_disparities + config_.min_disparity_px + config_.block_size_px())
    throw std::invalid_argument(
        fmt::format("disparity: images {} px wide are too narrow for {} disparities from {} px",
                    left.cols, config_.num_disparities, config_.min_disparity_px));
  to_grey(left, grey_left_);
  to_grey(right, grey_right_);
  matcher_->compute(grey_left_, grey_right_, fixed_);
  const bool masking = config_.min_texture_sigma > 0.0;
  if (masking)
    mask_ = low_texture_mask(grey_left_, config_.block_size_px(), config_.min_texture_sigma);
  out.create(fixed_.size(), CV_32F);
  // Anything below min_disparity is OpenCV's "invalid" ((min − 1) · 16).
  const int lowest_valid = config_.min_disparity_px * static_cast<int>(kFixedPointScale);
  const float scale = static_cast<float>(1.0 / kFixedPointScale);
  std::size_t valid = 0;
  for (int v = 0; v < fixed_.rows; ++v) {
    const auto* in = fixed_.ptr<std::int16_t>(v);
    const auto* low = masking ? mask_.ptr<std::uint8_t>(v) : nullptr;
    auto* d = out.ptr<float>(v);
    for (int u = 0; u < fixed_.cols; ++u) {
      const bool ok = in[u] >= lowest_valid && (low == nullptr || low[u] == 0);
      d[u] = ok ? static_cast<float>(in[u]) * scale : kInvalidDisparity;
      valid += ok ? 1U : 0U;
    }
  }
  valid_fraction_ = static_cast<double>(valid) / static_cast<double>(out.total());
}

}  // namespace sigtrack::stereo

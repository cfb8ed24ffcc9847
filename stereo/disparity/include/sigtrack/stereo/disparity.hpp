#pragma once
// The disparity map DM_2D (paper 2, Eq. 8) of a rectified pair by area correlation. The paper
// used an intensity-based area correlation with a recursive (running-sum) implementation [7];
// OpenCV's StereoBM is that method (sum of absolute differences over a block, running sums),
// StereoSGBM the modern semi-global alternative; config picks one (stereo.disparity.algorithm).
//
// Invalid pixels are NaN: what the matcher refuses (no unique match, left-right check, speckles,
// the columns left of the search range) and, for either matcher, low-texture pixels whose grey
// level varies by less than `min_texture_sigma` over the matching block (there, any match is
// a guess).

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/stereo_types.hpp"

namespace sigtrack::stereo {

enum class MatcherKind { kBlockMatching, kSemiGlobal };
enum class SemiGlobalMode { kFivePaths, kThreeWay, kFullEightPaths };

struct DisparityConfig {
  MatcherKind algorithm = MatcherKind::kBlockMatching;
  int min_disparity_px = 0;
  int num_disparities = 96;    // a multiple of 16 (OpenCV)
  int bm_block_size_px = 11;   // odd, 5..255 (StereoBM)
  int sgbm_block_size_px = 5;  // odd (StereoSGBM: its smoothness term allows small blocks)
  int uniqueness_ratio_percent = 10;
  int speckle_window_px = 100;  // 0 = no speckle filter
  double speckle_range_px = 2.0;
  int disp12_max_diff_px = 1;  // left-right consistency; < 0 = off
  int prefilter_cap = 31;
  int bm_texture_threshold = 10;  // StereoBM's own (sum of |x-Sobel| over the block)
  // SGBM smoothness: P1 = p1_per_pixel · channels · block², P2 likewise (OpenCV's sample values).
  double sgbm_p1_per_pixel = 8.0;
  double sgbm_p2_per_pixel = 32.0;
  SemiGlobalMode sgbm_mode = SemiGlobalMode::kFivePaths;
  // Grey-level standard deviation over the block below which a pixel is masked (0 = off).
  double min_texture_sigma = 2.0;

  // Throws std::invalid_argument naming the field for values OpenCV would refuse or misread.
  void validate() const;
  int max_disparity_px() const { return min_disparity_px + num_disparities - 1; }
  // The block of the configured matcher.
  int block_size_px() const {
    return algorithm == MatcherKind::kBlockMatching ? bm_block_size_px : sgbm_block_size_px;
  }
};

// Reads `stereo.disparity` (every key optional, defaults above); errors name file, line, key.
DisparityConfig load_disparity_config(const config::Section& section);

std::string describe(const DisparityConfig& config);

// Pixels whose grey level has a standard deviation below `min_sigma` over a block × block
// window: CV_8U, 255 = low texture. `grey` is CV_8UC1.
cv::Mat low_texture_mask(const cv::Mat& grey, int block_size_px, double min_sigma);

class DisparityMatcher {
 public:
  explicit DisparityMatcher(const DisparityConfig& config);

  // Disparity of a rectified pair (8-bit grey or BGR, the same size), aligned with the left
  // image, in pixels (CV_32F), NaN where invalid. Throws std::invalid_argument for images of
  // different sizes or types, empty images, or images narrower than the search range.
  void compute(const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity_px);
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right);

  const DisparityConfig& config() const { return config_; }
  // Fraction of the last map's pixels that are valid.
  double valid_fraction() const { return valid_fraction_; }

 private:
  DisparityConfig config_;
  cv::Ptr<cv::StereoMatcher> matcher_;
  cv::Mat grey_left_, grey_right_, fixed_, mask_;
  double valid_fraction_ = 0.0;
};

}  // namespace sigtrack::stereo

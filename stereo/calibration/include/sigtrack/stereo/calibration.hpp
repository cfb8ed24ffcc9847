#pragma once
// Stereo calibration and rectification (paper 2 §3.4: "left and right images are calibrated by
// affine transformation in advance"; today: a chessboard calibration, cv::stereoCalibrate and
// cv::stereoRectify, with the paper's affine alignment as the fallback for a rig nobody
// calibrated).
//
// Three models of a rig, one file format (cv::FileStorage YAML, written by write_calibration_file):
//   chessboard  intrinsics K1, K2, distortion D1, D2, the right camera's pose R, T against the
//               left (OpenCV: x_right = R·x_left + T, T in metres), the rectification R1, R2,
//               P1, P2, Q and the RMS reprojection error; images are undistorted and rectified.
//   affine      an ideal pinhole rig (field of view, baseline) whose right image is first warped
//               by a 2×3 affine matrix so that its rows line up with the left's (the paper's way):
//               found from feature matches of any textured pair (estimate_affine_alignment).
//   ideal       the same without the warp: already rectified images (the simulator's).
//
// The body frame sits at the middle of the baseline unless the file says otherwise
// (`left_camera_in_body_m`), axes of the rectified left camera (x forward, y left, z up).
//
// This is the module's I/O part: it reads and writes calibration files and image lists.

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/stereo_types.hpp"

namespace sigtrack::stereo {

// A calibration file that is missing, unreadable or lacks what it needs; what() names the file.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CalibrationModel { kChessboard, kAffine, kIdeal };
std::string model_name(CalibrationModel model);

struct StereoCalibration {
  CalibrationModel model = CalibrationModel::kIdeal;
  cv::Size image_size;
  // chessboard (CV_64F): K 3×3, D 1×N, R 3×3, T 3×1, R1/R2 3×3, P1/P2 3×4, Q 4×4.
  cv::Mat K1, D1, K2, D2, R, T, E, F, R1, R2, P1, P2, Q;
  double rms_reprojection_px = -1.0;  // stereoCalibrate's RMS (-1: not calibrated so)
  std::size_t pairs_used = 0;
  // affine / ideal: the rectified pinhole model of both images and the baseline.
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  double baseline_m = 0.0;
  cv::Matx23d affine_left = cv::Matx23d(1, 0, 0, 0, 1, 0);
  cv::Matx23d affine_right = cv::Matx23d(1, 0, 0, 0, 1, 0);
  // Where the left camera is in the body frame; empty = half the baseline to the left.
  std::optional<geometry::Point3> left_camera_in_body_m;

  // The rectified rig (camera model of the rectified images, baseline, body offset).
  RectifiedRig rectified_rig() const;
};

// An ideal rectified rig: square pixels, principal point at the image centre (PinholeCamera::
// from_hfov), no distortion.
StereoCalibration ideal_calibration(cv::Size image_size, double hfov_deg, double baseline_m);

// The rig when no calibration file is given: `stereo.rig` (hfov_deg, baseline_m, affine_right,
// body_origin). Reads its keys and returns an ideal or affine model for `image_size`.
struct RigConfig {
  std::filesystem::path calibration_file;  // empty: the ideal/affine model below
  double hfov_deg = 60.0;
  double baseline_m = 0.12;
  cv::Matx23d affine_right = cv::Matx23d(1, 0, 0, 0, 1, 0);
  bool origin_at_midpoint = true;  // else at the left camera
};
RigConfig load_rig_config(const config::Section& rig);
// The model RigConfig describes when it names no calibration file (ideal, or affine when
// affine_right is not the identity).
StereoCalibration fallback_calibration(const RigConfig& rig, cv::Size image_size);

// cv::FileStorage YAML. Writing throws CalibrationError when the file cannot be written.
void write_calibration_file(const std::filesystem::path& path, const StereoCalibration& cal);
// Throws CalibrationError naming the file for a missing or unparsable file, a missing or
// malformed entry, or an unknown model.
StereoCalibration read_calibration_file(const std::filesystem::path& path);

// Chessboard calibration (issue 7, "Calibration").
struct ChessboardOptions {
  cv::Size inner_corners{9, 6};  // OpenCV's sample boards
  double square_size_m = 0.025;
  // stereoRectify's alpha: 0 = only valid pixels in the rectified images, 1 = all source pixels.
  double rectify_alpha = 0.0;
  // cornerSubPix window half-size, px.
  int subpixel_window_px = 11;
  // Rational model (k4..k6) as OpenCV's stereo_calib sample; else k1, k2, p1, p2, k3.
  bool rational_model = false;
};
ChessboardOptions load_chessboard_options(const config::Section& calibration);

struct ImagePair {
  std::string name;  // for messages: the files or the frame index
  cv::Mat left, right;
};

struct ChessboardResult {
  StereoCalibration calibration;
  double rms_left_px = 0.0;  // each camera's own calibrateCamera RMS
  double rms_right_px = 0.0;
  std::vector<std::string> used;     // names of the pairs whose corners were found in both images
  std::vector<std::string> skipped;  // "name: why"
};

// Finds the corners in every pair, calibrates each camera, then stereoCalibrate (intrinsics as
// the starting guess) and stereoRectify (CALIB_ZERO_DISPARITY). Throws std::invalid_argument for
// pairs of different image sizes and std::runtime_error when fewer than 3 pairs show the board.
ChessboardResult calibrate_chessboard(const std::vector<ImagePair>& pairs,
                                      const ChessboardOptions& options);

// OpenCV's stereo image list (stereo_calib.xml: <imagelist> of alternating left, right file
// names, relative to the list's folder), as pairs of paths. Throws CalibrationError.
std::vector<std::pair<std::filesystem::path, std::filesystem::path>> read_image_list(
    const std::filesystem::path& list_file);
// Loads the pairs (grey); throws CalibrationError naming a file that does not load.
std::vector<ImagePair> load_image_pairs(
    const std::vector<std::pair<std::filesystem::path, std::filesystem::path>>& files);

// The paper's affine calibration: a 2×3 warp of the right image that lines its rows up with the
// left's, from ORB matches (RANSAC). Only the row is fitted (the warp keeps u, so the disparity is
// the scene's): (u_r, v_r) → (u_r, v_l). Throws std::runtime_error with fewer than
// `min_matches` inlier matches.
struct AffineOptions {
  int max_features = 2000;
  int min_matches = 30;
  double ransac_threshold_px = 1.0;
};
struct AffineResult {
  cv::Matx23d affine_right;
  std::size_t matches = 0;
  std::size_t inliers = 0;
  double rms_row_error_px = 0.0;  // of the inliers after the warp
};
AffineResult estimate_affine_alignment(const cv::Mat& left, const cv::Mat& right,
                                       const AffineOptions& options = {});

// Undistorts and rectifies pairs by one calibration (maps made once).
class Rectifier {
 public:
  explicit Rectifier(StereoCalibration calibration);

  // Throws std::invalid_argument when the images are not the calibration's size (naming both).
  void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_out,
               cv::Mat& right_out) const;

  const StereoCalibration& calibration() const { return calibration_; }
  const RectifiedRig& rig() const { return rig_; }
  cv::Size image_size() const { return calibration_.image_size; }

 private:
  StereoCalibration calibration_;
  RectifiedRig rig_;
  cv::Mat map_left_x_, map_left_y_, map_right_x_, map_right_y_;
};

}  // namespace sigtrack::stereo

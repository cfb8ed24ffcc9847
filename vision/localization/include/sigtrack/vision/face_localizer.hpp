#pragma once
// Face localization (paper 1 §4.2, paper 2 §3.2 Eq. (4)): a face box in the image to distance,
// azimuth and elevation in the camera (body) frame. Azimuth positive to the robot's left, 0
// straight ahead; elevation positive up (DESIGN.md, "Coordinates").
//
// Two models:
// - pinhole (ours, the default): the box centre's ray through a calibrated pinhole camera
//   (intrinsics file, optionally with lens distortion) or, uncalibrated, one made from the
//   nominal horizontal field of view; depth from the face's size, Z = f S / s (the paper's
//   r = C1 / w with C1 = f S), reported as the horizontal (floor-plane) distance along the ray.
// - paper_eq4: Eq. (4) as printed, r = C1 / w, theta = asin((x - X/2) / (C2 r)),
//   phi = asin((Y/2 - y) / (C2 r)), with the paper's sign of theta flipped to ours. C1 and C2
//   are "constants defined by the size of the image plane and the image angle of the camera";
//   unset, they are derived from the field of view: C1 = f S, C2 = f / r_ref. The printed
//   equation ties the angles to the distance, so it matches the pinhole ray only near r_ref;
//   it is kept for comparison with the paper, not as the default.
//
// The face size is the box height by default (ours): YuNet's box height varies about half as
// much as its width from frame to frame (measured on simulator video), and the paper's w x w box
// makes either the same number.

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack::vision {

enum class LocalizationModel { kPinhole, kPaperEq4 };
enum class FaceSizeMeasure { kBoxHeight, kBoxWidth };

struct LocalizationConfig {
  LocalizationModel model = LocalizationModel::kPinhole;
  std::optional<std::filesystem::path> intrinsics_file;
  double hfov_deg = 60.0;  // uncalibrated camera: nominal horizontal field of view
  FaceSizeMeasure size_measure = FaceSizeMeasure::kBoxHeight;
  double nominal_face_size_m = 0.16;  // what the chosen box dimension spans on an average face
  std::optional<double> c1_px_m;      // Eq. (4)
  std::optional<double> c2_px_per_m;  // Eq. (4)
  double reference_distance_m = 1.5;  // Eq. (4): where C2 = f / r_ref matches the pinhole
};

LocalizationConfig load_localization_config(const config::Section& section);

// A camera calibration: OpenCV's FileStorage format (YAML or XML) as its calibration sample and
// cv::FileStorage write it: camera_matrix (3x3), optional distortion_coefficients, image_width,
// image_height.
struct CameraIntrinsics {
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  int width_px = 0, height_px = 0;
  std::vector<double> distortion;  // k1 k2 p1 p2 [k3 ...]; empty = none
};

// Throws std::runtime_error naming the file and the missing or malformed entry.
CameraIntrinsics read_intrinsics_file(const std::filesystem::path& path);

struct FaceLocation {
  double distance_m = 0.0;
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
};

class FaceLocalizer {
 public:
  // `intrinsics` (if any) of another size than `image_size` are scaled to it when the aspect
  // ratio is the same; otherwise std::invalid_argument.
  FaceLocalizer(const LocalizationConfig& cfg, cv::Size image_size,
                const std::optional<CameraIntrinsics>& intrinsics = std::nullopt);

  FaceLocation locate(const cv::Rect2f& box) const;
  const geometry::PinholeCamera& camera() const { return camera_; }
  double c1_px_m() const { return c1_; }
  double c2_px_per_m() const { return c2_; }
  std::string describe() const;

 private:
  LocalizationConfig cfg_;
  cv::Size size_;
  geometry::PinholeCamera camera_;
  cv::Mat camera_matrix_, distortion_;
  double c1_ = 0.0, c2_ = 0.0;
  bool calibrated_ = false;
};

}  // namespace sigtrack::vision

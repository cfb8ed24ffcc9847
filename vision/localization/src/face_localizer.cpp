#include "sigtrack/vision/face_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

namespace sigtrack::vision {
namespace {

// Intrinsics of another image size are scaled when the aspect ratios agree to this precision.
constexpr double kAspectTolerance = 1e-3;

geometry::PinholeCamera make_camera(const LocalizationConfig& cfg, cv::Size size,
                                    const std::optional<CameraIntrinsics>& k) {
  if (size.width <= 0 || size.height <= 0) {
    throw std::invalid_argument("FaceLocalizer: image size must be positive");
  }
  if (!k) return geometry::PinholeCamera::from_hfov(size.width, size.height, cfg.hfov_deg);
  double sx = 1.0, sy = 1.0;
  if (k->width_px != size.width || k->height_px != size.height) {
    sx = static_cast<double>(size.width) / k->width_px;
    sy = static_cast<double>(size.height) / k->height_px;
    if (std::abs(sx - sy) > kAspectTolerance * std::max(sx, sy)) {
      throw std::invalid_argument("camera intrinsics are for " + std::to_string(k->width_px) + "x" +
                                  std::to_string(k->height_px) + " images, the frames are " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height) +
                                  " (another aspect ratio: recalibrate)");
    }
  }
  return geometry::PinholeCamera(k->fx_px * sx, k->fy_px * sy, k->cx_px * sx, k->cy_px * sy,
                                 size.width, size.height);
}

}  // namespace

LocalizationConfig load_localization_config(const config::Section& s) {
  LocalizationConfig cfg;
  cfg.model = s.get_choice("model", "pinhole", {"pinhole", "paper_eq4"}) == "pinhole"
                  ? LocalizationModel::kPinhole
                  : LocalizationModel::kPaperEq4;
  cfg.intrinsics_file = s.optional_path("intrinsics_file");
  cfg.hfov_deg = s.get_in_range<double>("hfov_deg", cfg.hfov_deg, 1.0, 179.0);
  cfg.size_measure =
      s.get_choice("face_size_from", "box_height", {"box_height", "box_width"}) == "box_height"
          ? FaceSizeMeasure::kBoxHeight
          : FaceSizeMeasure::kBoxWidth;
  cfg.nominal_face_size_m =
      s.get_in_range<double>("nominal_face_size_m", cfg.nominal_face_size_m, 0.01, 1.0);
  if (const auto eq4 = s.optional_section("paper_eq4")) {
    if (auto c1 = eq4->optional<double>("c1_px_m")) {
      if (*c1 <= 0) throw eq4->error("c1_px_m", "must be > 0");
      cfg.c1_px_m = c1;
    }
    if (auto c2 = eq4->optional<double>("c2_px_per_m")) {
      if (*c2 <= 0) throw eq4->error("c2_px_per_m", "must be > 0");
      cfg.c2_px_per_m = c2;
    }
    cfg.reference_distance_m =
        eq4->get_in_range<double>("reference_distance_m", cfg.reference_distance_m, 0.05, 100.0);
  }
  return cfg;
}

CameraIntrinsics read_intrinsics_file(const std::filesystem::path& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path.string(), cv::FileStorage::READ)) {
      throw std::runtime_error("camera intrinsics file '" + path.string() + "': cannot open it");
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error("camera intrinsics file '" + path.string() +
                             "': not an OpenCV YAML/XML file: " + e.what());
  }
  const auto fail = [&](const std::string& what) -> std::runtime_error {
    return std::runtime_error("camera intrinsics file '" + path.string() + "': " + what);
  };
  cv::Mat k;
  fs["camera_matrix"] >> k;
  if (k.empty()) throw fail("no camera_matrix (a 3x3 matrix, as cv::calibrateCamera gives)");
  if (k.rows != 3 || k.cols != 3) throw fail("camera_matrix is not 3x3");
  k.convertTo(k, CV_64F);
  CameraIntrinsics out;
  out.fx_px = k.at<double>(0, 0);
  out.fy_px = k.at<double>(1, 1);
  out.cx_px = k.at<double>(0, 2);
  out.cy_px = k.at<double>(1, 2);
  if (!(out.fx_px > 0 && out.fy_px > 0)) throw fail("camera_matrix has no positive focal lengths");
  int w = 0, h = 0;
  fs["image_width"] >> w;
  fs["image_height"] >> h;
  if (w <= 0 || h <= 0) throw fail("no image_width / image_height (the calibrated image size)");
  out.width_px = w;
  out.height_px = h;
  cv::Mat d;
  fs["distortion_coefficients"] >> d;
  if (!d.empty()) {
    d.convertTo(d, CV_64F);
    d = d.reshape(1, 1);
    if (d.cols != 4 && d.cols != 5 && d.cols != 8 && d.cols != 12 && d.cols != 14) {
      throw fail("distortion_coefficients must have 4, 5, 8, 12 or 14 values");
    }
    out.distortion.assign(d.ptr<double>(0), d.ptr<double>(0) + d.cols);
  }
  return out;
}

FaceLocalizer::FaceLocalizer(const LocalizationConfig& cfg, cv::Size image_size,
                             const std::optional<CameraIntrinsics>& intrinsics)
    : cfg_(cfg),
      size_(image_size),
      camera_(make_camera(cfg, image_size, intrinsics)),
      calibrated_(intrinsics.has_value()) {
  camera_matrix_ = (cv::Mat_<double>(3, 3) << camera_.fx_px(), 0, camera_.cx_px(), 0,
                    camera_.fy_px(), camera_.cy_px(), 0, 0, 1);
  if (intrinsics && !intrinsics->distortion.empty()) {
    distortion_ = cv::Mat(intrinsics->distortion, true).reshape(1, 1);
  }
  const double f =
      cfg_.size_measure == FaceSizeMeasure::kBoxHeight ? camera_.fy_px() : camera_.fx_px();
  c1_ = cfg_.c1_px_m.value_or(f * cfg_.nominal_face_size_m);
  c2_ = cfg_.c2_px_per_m.value_or(camera_.fx_px() / cfg_.reference_distance_m);
}

FaceLocation FaceLocalizer::locate(const cv::Rect2f& box) const {
  double u = box.x + box.width / 2.0;
  double v = box.y + box.height / 2.0;
  const double size_px = cfg_.size_measure == FaceSizeMeasure::kBoxHeight ? box.height : box.width;
  FaceLocation loc;
  if (size_px <= 0) return loc;
  if (cfg_.model == LocalizationModel::kPaperEq4) {
    // Eq. (4), paper 2 (paper 1, §4.2): r = C1 / w; the paper's theta grows to the right of the
    // image, ours to the left (REP 103), hence the minus sign.
    const double r = c1_ / size_px;
    const double sin_theta = std::clamp((u - size_.width / 2.0) / (c2_ * r), -1.0, 1.0);
    const double sin_phi = std::clamp((size_.height / 2.0 - v) / (c2_ * r), -1.0, 1.0);
    loc.distance_m = r;
    loc.azimuth_deg = -geometry::rad_to_deg(std::asin(sin_theta));
    loc.elevation_deg = geometry::rad_to_deg(std::asin(sin_phi));
    return loc;
  }
  if (!distortion_.empty()) {
    std::vector<cv::Point2d> in{{u, v}}, out;
    cv::undistortPoints(in, out, camera_matrix_, distortion_, cv::noArray(), camera_matrix_);
    u = out[0].x;
    v = out[0].y;
  }
  const double depth_m = c1_ / size_px;  // Z = f S / s
  const double lateral = (camera_.cx_px() - u) / camera_.fx_px();
  loc.distance_m = depth_m * std::hypot(1.0, lateral);  // horizontal length of the ray to depth Z
  loc.azimuth_deg = camera_.pixel_azimuth_deg(u);
  loc.elevation_deg = camera_.pixel_elevation_deg(u, v);
  return loc;
}

std::string FaceLocalizer::describe() const {
  const std::string size =
      cfg_.size_measure == FaceSizeMeasure::kBoxHeight ? "box height" : "box width";
  if (cfg_.model == LocalizationModel::kPaperEq4) {
    return "paper Eq. (4): r = C1/w with C1 = " + std::to_string(c1_) + " px m (" + size +
           "), C2 = " + std::to_string(c2_) + " px/m";
  }
  return std::string("pinhole ") + (calibrated_ ? "from the intrinsics file" : "from the nominal") +
         " (fx " + std::to_string(camera_.fx_px()) + " px, hfov " +
         std::to_string(camera_.hfov_deg()) + " deg" +
         (distortion_.empty() ? "" : ", undistorted") + "), distance from the " + size + " of a " +
         std::to_string(cfg_.nominal_face_size_m) + " m face";
}

}  // namespace sigtrack::vision

#include "sigtrack/stereo/calibration.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sigtrack::stereo {

namespace fs = std::filesystem;

namespace {

const cv::Matx23d kIdentityAffine(1, 0, 0, 0, 1, 0);

bool is_identity(const cv::Matx23d& a) {
  return cv::norm(cv::Mat(a), cv::Mat(kIdentityAffine), cv::NORM_INF) < 1e-12;
}

cv::Mat to_grey(const cv::Mat& in) {
  if (in.channels() == 1) return in;
  cv::Mat g;
  cv::cvtColor(in, g, in.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

std::string size_text(cv::Size s) { return fmt::format("{}x{}", s.width, s.height); }

}  // namespace

std::string model_name(CalibrationModel model) {
  switch (model) {
    case CalibrationModel::kChessboard:
      return "chessboard";
    case CalibrationModel::kAffine:
      return "affine";
    case CalibrationModel::kIdeal:
      return "ideal";
  }
  return "?";
}

RectifiedRig StereoCalibration::rectified_rig() const {
  double fx = fx_px, fy = fy_px, cx = cx_px, cy = cy_px, b = baseline_m;
  if (model == CalibrationModel::kChessboard) {
    // The rectified projections: P2(0,3) = −f·B for a right camera to the right of the left.
    fx = P1.at<double>(0, 0);
    fy = P1.at<double>(1, 1);
    cx = P1.at<double>(0, 2);
    cy = P1.at<double>(1, 2);
    b = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  }
  geometry::PinholeCamera camera(fx, fy, cx, cy, image_size.width, image_size.height);
  const geometry::Point3 left = left_camera_in_body_m.value_or(geometry::Point3{0.0, 0.5 * b, 0.0});
  return RectifiedRig{geometry::StereoRig(camera, b), left};
}

StereoCalibration ideal_calibration(cv::Size image_size, double hfov_deg, double baseline_m) {
  if (image_size.width <= 0 || image_size.height <= 0)
    throw std::invalid_argument("ideal rig: image size " + size_text(image_size));
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0))
    throw std::invalid_argument(fmt::format("ideal rig: hfov_deg {} is not in (0, 180)", hfov_deg));
  if (!(baseline_m > 0.0))
    throw std::invalid_argument(fmt::format("ideal rig: baseline_m {} is not > 0", baseline_m));
  const auto cam =
      geometry::PinholeCamera::from_hfov(image_size.width, image_size.height, hfov_deg);
  StereoCalibration c;
  c.model = CalibrationModel::kIdeal;
  c.image_size = image_size;
  c.fx_px = cam.fx_px();
  c.fy_px = cam.fy_px();
  c.cx_px = cam.cx_px();
  c.cy_px = cam.cy_px();
  c.baseline_m = baseline_m;
  return c;
}

RigConfig load_rig_config(const config::Section& s) {
  RigConfig r;
  if (const auto p = s.optional_path("calibration_file"); p && !p->empty()) r.calibration_file = *p;
  r.hfov_deg = s.get_in_range<double>("hfov_deg", r.hfov_deg, 1.0, 179.0);
  r.baseline_m = s.get_in_range<double>("baseline_m", r.baseline_m, 1e-4, 100.0);
  const auto a = s.get<std::vector<double>>("affine_right", {1, 0, 0, 0, 1, 0});
  if (a.size() != 6)
    throw s.error("affine_right",
                  fmt::format("expected 6 numbers (a 2x3 matrix, row by row), got {}", a.size()));
  r.affine_right = cv::Matx23d(a[0], a[1], a[2], a[3], a[4], a[5]);
  r.origin_at_midpoint =
      s.get_choice("body_origin", "midpoint", {"midpoint", "left_camera"}) == "midpoint";
  return r;
}

StereoCalibration fallback_calibration(const RigConfig& rig, cv::Size image_size) {
  auto c = ideal_calibration(image_size, rig.hfov_deg, rig.baseline_m);
  if (!is_identity(rig.affine_right)) {
    c.model = CalibrationModel::kAffine;
    c.affine_right = rig.affine_right;
  }
  if (!rig.origin_at_midpoint) c.left_camera_in_body_m = geometry::Point3{};
  return c;
}

// ---------------------------------------------------------------- file

void write_calibration_file(const fs::path& path, const StereoCalibration& c) {
  cv::FileStorage f;
  try {
    if (!f.open(path.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML))
      throw CalibrationError("cannot write the calibration file " + path.string());
    f << "model" << model_name(c.model);
    f << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
    if (c.model == CalibrationModel::kChessboard) {
      f << "rms_reprojection_px" << c.rms_reprojection_px;
      f << "pairs_used" << static_cast<int>(c.pairs_used);
      f << "K1" << c.K1 << "D1" << c.D1 << "K2" << c.K2 << "D2" << c.D2;
      f << "R" << c.R << "T" << c.T;
      if (!c.E.empty()) f << "E" << c.E;
      if (!c.F.empty()) f << "F" << c.F;
      f << "R1" << c.R1 << "R2" << c.R2 << "P1" << c.P1 << "P2" << c.P2;
      if (!c.Q.empty()) f << "Q" << c.Q;
    } else {
      f << "fx_px" << c.fx_px << "fy_px" << c.fy_px << "cx_px" << c.cx_px << "cy_px" << c.cy_px;
      f << "baseline_m" << c.baseline_m;
      f << "affine_left" << cv::Mat(c.affine_left) << "affine_right" << cv::Mat(c.affine_right);
    }
    if (c.left_camera_in_body_m) {
      const auto& p = *c.left_camera_in_body_m;
      f << "left_camera_in_body_m" << std::vector<double>{p.x_m, p.y_m, p.z_m};
    }
    f.release();
  } catch (const cv::Exception& e) {
    throw CalibrationError("cannot write the calibration file " + path.string() + ": " + e.what());
  }
}

namespace {

cv::Mat read_matrix(const cv::FileStorage& f, const fs::path& path, const char* key, int rows,
                    int cols) {
  cv::Mat m;
  const auto node = f[key];
  if (node.empty())
    throw CalibrationError(fmt::format("calibration file {}: no '{}'", path.string(), key));
  try {
    node >> m;
  } catch (const cv::Exception&) {
    throw CalibrationError(
        fmt::format("calibration file {}: '{}' is not a matrix", path.string(), key));
  }
  if (m.empty() || (rows > 0 && m.rows != rows) || (cols > 0 && m.cols != cols))
    throw CalibrationError(fmt::format("calibration file {}: '{}' is {}x{}, expected {}x{}",
                                       path.string(), key, m.rows, m.cols, rows, cols));
  m.convertTo(m, CV_64F);
  return m;
}

double read_number(const cv::FileStorage& f, const fs::path& path, const char* key) {
  const auto node = f[key];
  if (node.empty() || (!node.isReal() && !node.isInt()))
    throw CalibrationError(fmt::format("calibration file {}: no number '{}'", path.string(), key));
  return static_cast<double>(node);
}

cv::Mat read_distortion(const cv::FileStorage& f, const fs::path& path, const char* key) {
  cv::Mat d = read_matrix(f, path, key, -1, -1);
  const int n = static_cast<int>(d.total());
  if ((d.rows != 1 && d.cols != 1) || !(n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
    throw CalibrationError(
        fmt::format("calibration file {}: '{}' has {} coefficients, expected 4, 5, 8, 12 or 14",
                    path.string(), key, n));
  return d.reshape(1, 1);
}

}  // namespace

StereoCalibration read_calibration_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw CalibrationError("calibration file " + path.string() + " does not exist");
  cv::FileStorage f;
  try {
    if (!f.open(path.string(), cv::FileStorage::READ))
      throw CalibrationError("cannot read the calibration file " + path.string());
  } catch (const cv::Exception& e) {
    throw CalibrationError("calibration file " + path.string() +
                           " is not a cv::FileStorage YAML/XML file: " + e.err);
  }
  StereoCalibration c;
  std::string model;
  if (f["model"].isString()) f["model"] >> model;
  if (model == "chessboard")
    c.model = CalibrationModel::kChessboard;
  else if (model == "affine")
    c.model = CalibrationModel::kAffine;
  else if (model == "ideal")
    c.model = CalibrationModel::kIdeal;
  else
    throw CalibrationError(fmt::format(
        "calibration file {}: 'model' is '{}', expected chessboard, affine or ideal (a file "
        "written by sig-stereo calibrate)",
        path.string(), model));
  c.image_size = {static_cast<int>(read_number(f, path, "image_width")),
                  static_cast<int>(read_number(f, path, "image_height"))};
  if (c.image_size.width <= 0 || c.image_size.height <= 0)
    throw CalibrationError(
        fmt::format("calibration file {}: image size {}", path.string(), size_text(c.image_size)));
  if (c.model == CalibrationModel::kChessboard) {
    c.K1 = read_matrix(f, path, "K1", 3, 3);
    c.D1 = read_distortion(f, path, "D1");
    c.K2 = read_matrix(f, path, "K2", 3, 3);
    c.D2 = read_distortion(f, path, "D2");
    c.R = read_matrix(f, path, "R", 3, 3);
    c.T = read_matrix(f, path, "T", -1, -1);
    if (c.T.total() != 3)
      throw CalibrationError("calibration file " + path.string() + ": 'T' must hold 3 numbers");
    c.T = c.T.reshape(1, 3);
    c.R1 = read_matrix(f, path, "R1", 3, 3);
    c.R2 = read_matrix(f, path, "R2", 3, 3);
    c.P1 = read_matrix(f, path, "P1", 3, 4);
    c.P2 = read_matrix(f, path, "P2", 3, 4);
    if (!f["Q"].empty()) c.Q = read_matrix(f, path, "Q", 4, 4);
    if (!f["rms_reprojection_px"].empty())
      c.rms_reprojection_px = read_number(f, path, "rms_reprojection_px");
    if (!(c.P2.at<double>(0, 3) < 0.0))
      throw CalibrationError(
          fmt::format("calibration file {}: P2 puts the right camera to the left of the left one "
                      "(P2[0][3] = {} must be < 0): were the images swapped?",
                      path.string(), c.P2.at<double>(0, 3)));
  } else {
    c.fx_px = read_number(f, path, "fx_px");
    c.fy_px = read_number(f, path, "fy_px");
    c.cx_px = read_number(f, path, "cx_px");
    c.cy_px = read_number(f, path, "cy_px");
    c.baseline_m = read_number(f, path, "baseline_m");
    if (!(c.fx_px > 0 && c.fy_px > 0 && c.baseline_m > 0))
      throw CalibrationError("calibration file " + path.string() +
                             ": fx_px, fy_px and baseline_m must be > 0");
    if (!f["affine_left"].empty())
      c.affine_left = cv::Matx23d(read_matrix(f, path, "affine_left", 2, 3));
    if (!f["affine_right"].empty())
      c.affine_right = cv::Matx23d(read_matrix(f, path, "affine_right", 2, 3));
  }
  if (!f["left_camera_in_body_m"].empty()) {
    std::vector<double> p;
    f["left_camera_in_body_m"] >> p;
    if (p.size() != 3)
      throw CalibrationError("calibration file " + path.string() +
                             ": left_camera_in_body_m must hold 3 numbers (x, y, z)");
    c.left_camera_in_body_m = geometry::Point3{p[0], p[1], p[2]};
  }
  return c;
}

// ---------------------------------------------------------------- chessboard

ChessboardOptions load_chessboard_options(const config::Section& s) {
  ChessboardOptions o;
  const auto corners = s.get<std::vector<int>>("board_inner_corners", {9, 6});
  if (corners.size() != 2 || corners[0] < 2 || corners[1] < 2)
    throw s.error("board_inner_corners", "expected [columns, rows] of inner corners, each >= 2");
  o.inner_corners = {corners[0], corners[1]};
  o.square_size_m = s.get_in_range<double>("square_size_m", o.square_size_m, 1e-4, 10.0);
  o.rectify_alpha = s.get_in_range<double>("rectify_alpha", o.rectify_alpha, -1.0, 1.0);
  o.subpixel_window_px = s.get_in_range<int>("subpixel_window_px", o.subpixel_window_px, 1, 50);
  o.rational_model = s.get<bool>("rational_model", o.rational_model);
  return o;
}

ChessboardResult calibrate_chessboard(const std::vector<ImagePair>& pairs,
                                      const ChessboardOptions& o) {
  ChessboardResult result;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  cv::Size size;
  for (const auto& p : pairs) {
    if (p.left.empty() || p.right.empty()) {
      result.skipped.push_back(p.name + ": an empty image");
      continue;
    }
    if (p.left.size() != p.right.size())
      throw std::invalid_argument(
          fmt::format("calibrate: pair {}: the left image is {} but the "
                      "right {}",
                      p.name, size_text(p.left.size()), size_text(p.right.size())));
    if (size.area() == 0) size = p.left.size();
    if (p.left.size() != size)
      throw std::invalid_argument(fmt::format("calibrate: pair {} is {} but the first pair is {}",
                                              p.name, size_text(p.left.size()), size_text(size)));
    std::vector<cv::Point2f> corners[2];
    bool found = true;
    const cv::Mat* images[2] = {&p.left, &p.right};
    for (int side = 0; side < 2 && found; ++side) {
      const cv::Mat grey = to_grey(*images[side]);
      found =
          cv::findChessboardCorners(grey, o.inner_corners, corners[side],
                                    cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (!found) {
        result.skipped.push_back(fmt::format("{}: no {}x{} board in the {} image", p.name,
                                             o.inner_corners.width, o.inner_corners.height,
                                             side == 0 ? "left" : "right"));
        break;
      }
      cv::cornerSubPix(grey, corners[side], {o.subpixel_window_px, o.subpixel_window_px}, {-1, -1},
                       cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
    }
    if (!found) continue;
    left_points.push_back(std::move(corners[0]));
    right_points.push_back(std::move(corners[1]));
    result.used.push_back(p.name);
  }
  if (left_points.size() < 3)
    throw std::runtime_error(fmt::format(
        "calibrate: the {}x{} board was found in both images of {} pairs; at least 3 are needed{}",
        o.inner_corners.width, o.inner_corners.height, left_points.size(),
        result.skipped.empty() ? "" : " (" + result.skipped.front() + ", ...)"));
  // The board's corners in its own plane, metres.
  std::vector<cv::Point3f> board;
  for (int r = 0; r < o.inner_corners.height; ++r)
    for (int c = 0; c < o.inner_corners.width; ++c)
      board.emplace_back(static_cast<float>(c * o.square_size_m),
                         static_cast<float>(r * o.square_size_m), 0.0F);
  const std::vector<std::vector<cv::Point3f>> object_points(left_points.size(), board);
  const int model_flags = o.rational_model ? cv::CALIB_RATIONAL_MODEL : 0;
  StereoCalibration& c = result.calibration;
  c.model = CalibrationModel::kChessboard;
  c.image_size = size;
  std::vector<cv::Mat> rvecs, tvecs;
  result.rms_left_px =
      cv::calibrateCamera(object_points, left_points, size, c.K1, c.D1, rvecs, tvecs, model_flags);
  result.rms_right_px =
      cv::calibrateCamera(object_points, right_points, size, c.K2, c.D2, rvecs, tvecs, model_flags);
  // Each camera's own solution is the starting point; stereoCalibrate refines it with the pose.
  c.rms_reprojection_px = cv::stereoCalibrate(
      object_points, left_points, right_points, c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, c.E, c.F,
      cv::CALIB_USE_INTRINSIC_GUESS | model_flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  c.pairs_used = left_points.size();
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                    cv::CALIB_ZERO_DISPARITY, o.rectify_alpha, size);
  for (cv::Mat* m :
       {&c.K1, &c.D1, &c.K2, &c.D2, &c.R, &c.T, &c.E, &c.F, &c.R1, &c.R2, &c.P1, &c.P2, &c.Q})
    m->convertTo(*m, CV_64F);
  if (!(c.P2.at<double>(0, 3) < 0.0))
    throw std::runtime_error(
        "calibrate: the right camera came out to the left of the left camera: swap the images");
  return result;
}

std::vector<std::pair<fs::path, fs::path>> read_image_list(const fs::path& list_file) {
  std::error_code ec;
  if (!fs::is_regular_file(list_file, ec))
    throw CalibrationError("image list " + list_file.string() + " does not exist");
  std::vector<std::string> names;
  try {
    cv::FileStorage f(list_file.string(), cv::FileStorage::READ);
    const auto node = f.getFirstTopLevelNode();
    if (node.type() != cv::FileNode::SEQ)
      throw CalibrationError("image list " + list_file.string() +
                             ": expected a sequence of file names (OpenCV's stereo_calib.xml)");
    for (const auto& n : node) names.push_back(static_cast<std::string>(n));
  } catch (const cv::Exception& e) {
    throw CalibrationError("image list " + list_file.string() + " does not parse: " + e.err);
  }
  if (names.empty() || names.size() % 2 != 0)
    throw CalibrationError(fmt::format(
        "image list {}: {} names; expected alternating left and right images, an even number",
        list_file.string(), names.size()));
  std::vector<std::pair<fs::path, fs::path>> pairs;
  const fs::path base = list_file.parent_path();
  const auto resolve = [&](const std::string& n) {
    const fs::path p(n);
    return p.is_absolute() ? p : base / p;
  };
  for (std::size_t i = 0; i < names.size(); i += 2)
    pairs.emplace_back(resolve(names[i]), resolve(names[i + 1]));
  return pairs;
}

std::vector<ImagePair> load_image_pairs(const std::vector<std::pair<fs::path, fs::path>>& files) {
  std::vector<ImagePair> pairs;
  for (const auto& [l, r] : files) {
    ImagePair p;
    p.name = l.filename().string() + "+" + r.filename().string();
    p.left = cv::imread(l.string(), cv::IMREAD_GRAYSCALE);
    if (p.left.empty()) throw CalibrationError("cannot read image " + l.string());
    p.right = cv::imread(r.string(), cv::IMREAD_GRAYSCALE);
    if (p.right.empty()) throw CalibrationError("cannot read image " + r.string());
    pairs.push_back(std::move(p));
  }
  return pairs;
}

// ---------------------------------------------------------------- affine

AffineResult estimate_affine_alignment(const cv::Mat& left, const cv::Mat& right,
                                       const AffineOptions& o) {
  if (left.empty() || right.empty() || left.size() != right.size())
    throw std::invalid_argument("affine alignment: expected two images of the same size");
  const cv::Mat gl = to_grey(left), gr = to_grey(right);
  auto orb = cv::ORB::create(o.max_features);
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  orb->detectAndCompute(gl, cv::noArray(), kl, dl);
  orb->detectAndCompute(gr, cv::noArray(), kr, dr);
  AffineResult result;
  if (dl.empty() || dr.empty())
    throw std::runtime_error("affine alignment: no features in one of the images (no texture?)");
  cv::BFMatcher matcher(cv::NORM_HAMMING, true);  // cross-checked matches only
  std::vector<cv::DMatch> matches;
  matcher.match(dr, dl, matches);
  // The warp keeps u: (u_r, v_r) → (u_r, v_l), so only the row is fitted.
  std::vector<cv::Point2f> from, to;
  for (const auto& m : matches) {
    const auto& pr = kr[static_cast<std::size_t>(m.queryIdx)].pt;
    const auto& pl = kl[static_cast<std::size_t>(m.trainIdx)].pt;
    from.push_back(pr);
    to.emplace_back(pr.x, pl.y);
  }
  result.matches = matches.size();
  if (static_cast<int>(from.size()) < o.min_matches)
    throw std::runtime_error(
        fmt::format("affine alignment: {} feature matches, {} needed", from.size(), o.min_matches));
  std::vector<uchar> inlier;
  cv::Mat a = cv::estimateAffine2D(from, to, inlier, cv::RANSAC, o.ransac_threshold_px);
  if (a.empty()) throw std::runtime_error("affine alignment: RANSAC found no consistent warp");
  double sq = 0.0;
  for (std::size_t i = 0; i < inlier.size(); ++i) {
    if (inlier[i] == 0U) continue;
    ++result.inliers;
    const double v =
        a.at<double>(1, 0) * from[i].x + a.at<double>(1, 1) * from[i].y + a.at<double>(1, 2);
    sq += (v - to[i].y) * (v - to[i].y);
  }
  if (static_cast<int>(result.inliers) < o.min_matches)
    throw std::runtime_error(fmt::format("affine alignment: {} inlier matches, {} needed",
                                         result.inliers, o.min_matches));
  result.rms_row_error_px = std::sqrt(sq / static_cast<double>(result.inliers));
  result.affine_right =
      cv::Matx23d(1, 0, 0, a.at<double>(1, 0), a.at<double>(1, 1), a.at<double>(1, 2));
  return result;
}

// ---------------------------------------------------------------- rectifier

Rectifier::Rectifier(StereoCalibration calibration)
    : calibration_(std::move(calibration)), rig_(calibration_.rectified_rig()) {
  if (calibration_.model == CalibrationModel::kChessboard) {
    cv::initUndistortRectifyMap(calibration_.K1, calibration_.D1, calibration_.R1, calibration_.P1,
                                calibration_.image_size, CV_16SC2, map_left_x_, map_left_y_);
    cv::initUndistortRectifyMap(calibration_.K2, calibration_.D2, calibration_.R2, calibration_.P2,
                                calibration_.image_size, CV_16SC2, map_right_x_, map_right_y_);
  }
}

void Rectifier::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_out,
                        cv::Mat& right_out) const {
  const cv::Size want = calibration_.image_size;
  if (left.size() != right.size())
    throw std::invalid_argument(fmt::format("the left image is {} but the right {}",
                                            size_text(left.size()), size_text(right.size())));
  if (left.size() != want)
    throw std::invalid_argument(fmt::format("the images are {} but the calibration ({}) is for {}",
                                            size_text(left.size()), model_name(calibration_.model),
                                            size_text(want)));
  switch (calibration_.model) {
    case CalibrationModel::kChessboard:
      cv::remap(left, left_out, map_left_x_, map_left_y_, cv::INTER_LINEAR);
      cv::remap(right, right_out, map_right_x_, map_right_y_, cv::INTER_LINEAR);
      return;
    case CalibrationModel::kAffine:
      if (is_identity(calibration_.affine_left))
        left_out = left;
      else
        cv::warpAffine(left, left_out, calibration_.affine_left, want, cv::INTER_LINEAR);
      if (is_identity(calibration_.affine_right))
        right_out = right;
      else
        cv::warpAffine(right, right_out, calibration_.affine_right, want, cv::INTER_LINEAR);
      return;
    case CalibrationModel::kIdeal:
      left_out = left;
      right_out = right;
      return;
  }
}

}  // namespace sigtrack::stereo

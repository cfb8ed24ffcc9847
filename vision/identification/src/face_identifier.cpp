#include "sigtrack/vision/face_identifier.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace sigtrack::vision {
namespace {

// Margin (pixels) around the source area of a crop when it is pre-scaled.
constexpr int kPrescaleMargin_px = 2;

// The similarity transform taking the eyes to their places in the crop.
cv::Mat eye_transform(const EyePair& eyes, const CropConfig& cfg, double& scale) {
  const cv::Point2f d = eyes.image_right - eyes.image_left;
  const double eye_px = std::hypot(d.x, d.y);
  if (!(eye_px > 0.0)) throw std::invalid_argument("align_face: the two eyes coincide");
  scale = cfg.eye_distance * cfg.width_px / eye_px;
  const double angle_deg = std::atan2(d.y, d.x) * 180.0 / CV_PI;
  const cv::Point2f mid = (eyes.image_left + eyes.image_right) * 0.5f;
  cv::Mat m = cv::getRotationMatrix2D(mid, angle_deg, scale);
  m.at<double>(0, 2) += cfg.width_px * 0.5 - mid.x;
  m.at<double>(1, 2) += cfg.height_px * cfg.eye_row - mid.y;
  return m;
}

cv::Mat to_grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace

IdentificationConfig load_identification_config(const config::Section& s) {
  IdentificationConfig cfg;
  if (const auto c = s.optional_section("crop")) {
    cfg.crop.width_px = c->get_in_range<int>("width_px", cfg.crop.width_px, 8, 512);
    cfg.crop.height_px = c->get_in_range<int>("height_px", cfg.crop.height_px, 8, 512);
    cfg.crop.eye_distance =
        c->get_in_range<double>("eye_distance", cfg.crop.eye_distance, 0.05, 1.0);
    cfg.crop.eye_row = c->get_in_range<double>("eye_row", cfg.crop.eye_row, 0.0, 1.0);
    cfg.crop.equalize_histogram = c->get<bool>("equalize_histogram", cfg.crop.equalize_histogram);
  }
  if (const auto v = s.optional_section("virtual_samples")) {
    cfg.virtual_samples.rotation_deg =
        v->get_in_range<double>("rotation_deg", cfg.virtual_samples.rotation_deg, 0.0, 45.0);
    cfg.virtual_samples.scale =
        v->get_in_range<double>("scale", cfg.virtual_samples.scale, 0.0, 0.5);
  }
  if (const auto c = s.optional_section("calibration")) {
    cfg.calibration.enabled = c->get<bool>("enabled", cfg.calibration.enabled);
    cfg.calibration.window = c->get_in_range<int>("window", cfg.calibration.window, 1, 100000);
  }
  if (const auto l = s.optional_section("online_lda")) {
    cfg.lda.max_pca_components =
        l->get_in_range<int>("max_pca_components", cfg.lda.max_pca_components, 1, 10000);
    cfg.lda.max_basis_vectors =
        l->get_in_range<int>("max_basis_vectors", cfg.lda.max_basis_vectors, 1, 20000);
    if (cfg.lda.max_basis_vectors < cfg.lda.max_pca_components) {
      throw l->error("max_basis_vectors", "must be at least max_pca_components (" +
                                              std::to_string(cfg.lda.max_pca_components) + ")");
    }
    cfg.lda.min_within_class_fraction = l->get_in_range<double>(
        "min_within_class_fraction", cfg.lda.min_within_class_fraction, 0.0, 1.0);
  }
  cfg.degrees_of_freedom =
      s.get_choice("degrees_of_freedom", "registered_faces",
                   {"registered_faces", "discriminant_dimensions"}) == "registered_faces"
          ? DegreesOfFreedom::kRegisteredFaces
          : DegreesOfFreedom::kDiscriminantDimensions;
  cfg.unknown_below_p_v = s.get_in_range<double>("unknown_below_p_v", cfg.unknown_below_p_v, 0, 1);
  cfg.unknown_above_distance_ratio = s.get_in_range<double>(
      "unknown_above_distance_ratio", cfg.unknown_above_distance_ratio, 0.0, 1.0);
  return cfg;
}

cv::Mat align_face(const cv::Mat& image, const EyePair& eyes, const CropConfig& cfg) {
  if (image.empty()) throw std::invalid_argument("align_face: empty image");
  const cv::Mat grey = to_grey(image);
  double scale = 1.0;
  cv::Mat m = eye_transform(eyes, cfg, scale);
  cv::Mat crop;
  if (scale < 1.0) {
    // Shrinking: area-average the source region first (a warp would alias), then align at 1:1.
    cv::Mat inv;
    cv::invertAffineTransform(m, inv);
    std::vector<cv::Point2f> corners{
        {0, 0},
        {static_cast<float>(cfg.width_px), 0},
        {0, static_cast<float>(cfg.height_px)},
        {static_cast<float>(cfg.width_px), static_cast<float>(cfg.height_px)}};
    cv::transform(corners, corners, inv);
    cv::Rect src = cv::boundingRect(corners);
    src.x -= kPrescaleMargin_px;
    src.y -= kPrescaleMargin_px;
    src.width += 2 * kPrescaleMargin_px;
    src.height += 2 * kPrescaleMargin_px;
    src &= cv::Rect(0, 0, grey.cols, grey.rows);
    if (src.area() > 0) {
      cv::Mat small;
      cv::resize(grey(src), small, cv::Size(), scale, scale, cv::INTER_AREA);
      const auto to_small = [&](cv::Point2f p) {
        return cv::Point2f(static_cast<float>((p.x - src.x + 0.5) * scale - 0.5),
                           static_cast<float>((p.y - src.y + 0.5) * scale - 0.5));
      };
      double unit = 1.0;
      const cv::Mat m2 =
          eye_transform({to_small(eyes.image_left), to_small(eyes.image_right)}, cfg, unit);
      cv::warpAffine(small, crop, m2, cv::Size(cfg.width_px, cfg.height_px), cv::INTER_LINEAR,
                     cv::BORDER_REPLICATE);
      return crop;
    }
  }
  cv::warpAffine(grey, crop, m, cv::Size(cfg.width_px, cfg.height_px), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  return crop;
}

cv::Mat transform_crop(const cv::Mat& crop, double rotation_deg, double scale,
                       const CropConfig& cfg) {
  const cv::Point2f centre(static_cast<float>(cfg.width_px * 0.5),
                           static_cast<float>(cfg.height_px * cfg.eye_row));
  const cv::Mat m = cv::getRotationMatrix2D(centre, rotation_deg, scale);
  cv::Mat out;
  cv::warpAffine(crop, out, m, crop.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

Eigen::VectorXd crop_vector(const cv::Mat& crop, const CropConfig& cfg) {
  if (crop.cols != cfg.width_px || crop.rows != cfg.height_px || crop.type() != CV_8UC1) {
    throw std::invalid_argument(
        "crop_vector: expected an 8-bit grey " + std::to_string(cfg.width_px) + "x" +
        std::to_string(cfg.height_px) + " crop, got " + std::to_string(crop.cols) + "x" +
        std::to_string(crop.rows) + " with " + std::to_string(crop.channels()) + " channels");
  }
  cv::Mat c;
  if (cfg.equalize_histogram) {
    cv::equalizeHist(crop, c);
  } else {
    c = crop;
  }
  Eigen::VectorXd v(cfg.width_px * cfg.height_px);
  for (int y = 0; y < c.rows; ++y) {
    const uchar* row = c.ptr<uchar>(y);
    for (int x = 0; x < c.cols; ++x) v(y * c.cols + x) = row[x];
  }
  v.array() -= v.mean();
  const double n = v.norm();
  if (n > 0) v /= n;
  return v;
}

Eigen::MatrixXd enrolment_vectors(const cv::Mat& crop, const IdentificationConfig& cfg) {
  std::vector<Eigen::VectorXd> cols{crop_vector(crop, cfg.crop)};
  const auto& vs = cfg.virtual_samples;
  if (vs.rotation_deg > 0) {
    cols.push_back(crop_vector(transform_crop(crop, vs.rotation_deg, 1.0, cfg.crop), cfg.crop));
    cols.push_back(crop_vector(transform_crop(crop, -vs.rotation_deg, 1.0, cfg.crop), cfg.crop));
  }
  if (vs.scale > 0) {
    cols.push_back(crop_vector(transform_crop(crop, 0.0, 1.0 + vs.scale, cfg.crop), cfg.crop));
    cols.push_back(crop_vector(transform_crop(crop, 0.0, 1.0 - vs.scale, cfg.crop), cfg.crop));
  }
  Eigen::MatrixXd m(cols.front().size(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < cols.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = cols[i];
  return m;
}

double p_v(double squared_distance, int degrees_of_freedom) {
  if (degrees_of_freedom < 1) return squared_distance <= 0.0 ? 1.0 : 0.0;
  if (!(squared_distance > 0.0)) return 1.0;
  // Eq. (4)/(5): the regularised upper incomplete gamma Q(L/2, d^2/2) (Boost.Math).
  return boost::math::gamma_q(degrees_of_freedom / 2.0, squared_distance / 2.0);
}

FaceIdentifier::FaceIdentifier(IdentificationConfig cfg)
    : cfg_(std::move(cfg)), lda_(cfg_.crop.width_px * cfg_.crop.height_px, cfg_.lda) {}

void FaceIdentifier::observe(const std::string& name, const Eigen::VectorXd& v) {
  if (!cfg_.calibration.enabled) return;
  const int c = lda_.find_class(name);
  if (c < 0 || lda_.classes().size() < 2) return;
  if (!lda_.solved()) lda_.solve();
  const int dims = lda_.dimensions();
  if (dims < 1) return;
  const double d2 = lda_.squared_distances(v)[static_cast<std::size_t>(c)];
  const double median_chi2 =
      boost::math::median(boost::math::chi_squared_distribution<double>(dims));
  ratios_.push_back(d2 / median_chi2);
  while (static_cast<int>(ratios_.size()) > cfg_.calibration.window) ratios_.pop_front();
  std::vector<double> sorted(ratios_.begin(), ratios_.end());
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  kappa_ = std::max(1.0, *mid);
}

void FaceIdentifier::rebuild(const std::vector<std::pair<std::string, cv::Mat>>& crops) {
  lda_ = OnlineLda(cfg_.crop.width_px * cfg_.crop.height_px, cfg_.lda);
  ratios_.clear();
  kappa_ = 1.0;
  for (const auto& [name, crop] : crops) {
    const Eigen::MatrixXd v = enrolment_vectors(crop, cfg_);
    observe(name, v.col(0));
    lda_.add(std::vector<std::string>(static_cast<std::size_t>(v.cols()), name), v);
  }
  lda_.solve();
}

void FaceIdentifier::enroll(const std::string& name, const cv::Mat& crop) {
  const Eigen::MatrixXd v = enrolment_vectors(crop, cfg_);
  observe(name, v.col(0));
  lda_.add(std::vector<std::string>(static_cast<std::size_t>(v.cols()), name), v);
  lda_.solve();
}

Identification FaceIdentifier::identify(const cv::Mat& crop) const {
  Identification out;
  const auto& classes = lda_.classes();
  if (classes.empty() || !lda_.solved()) return out;
  // The paper's L is the degree of the discriminant space, which it equates with the number of
  // registered faces; before there is an LDA space (one person, or one photo each) the distances
  // live in the whitened PCA space, whose dimensions are the degrees of freedom.
  out.degrees_of_freedom =
      cfg_.degrees_of_freedom == DegreesOfFreedom::kRegisteredFaces && lda_.discriminant()
          ? static_cast<int>(classes.size())
          : lda_.dimensions();
  std::vector<double> d2 = lda_.squared_distances(crop_vector(crop, cfg_.crop));
  for (double& d : d2) d /= kappa_;
  std::vector<std::size_t> order(d2.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return d2[a] < d2[b]; });
  const std::size_t n = std::min<std::size_t>(order.size(), static_cast<std::size_t>(cfg_.n_best));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = order[i];
    out.best.push_back({classes[c].label, std::sqrt(d2[c]), p_v(d2[c], out.degrees_of_freedom)});
  }
  // Without a discriminant space (one sample in all) there is nothing to measure a match with.
  if (order.size() >= 2 && d2[order[1]] > 0)
    out.distance_ratio = std::sqrt(d2[order[0]] / d2[order[1]]);
  out.unknown = lda_.dimensions() == 0 || out.best.empty() ||
                out.best.front().p_v < cfg_.unknown_below_p_v ||
                out.distance_ratio > cfg_.unknown_above_distance_ratio;
  return out;
}

}  // namespace sigtrack::vision

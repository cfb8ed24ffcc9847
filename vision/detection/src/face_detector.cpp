#include "sigtrack/vision/face_detector.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

#include "sigtrack/vision/data_path.hpp"

namespace sigtrack::vision {
namespace {

bool file_exists(const std::filesystem::path& p) {
  std::error_code ec;
  return !p.empty() && std::filesystem::is_regular_file(p, ec);
}

}  // namespace

FaceDetector::~FaceDetector() = default;

DetectionConfig load_detection_config(const config::Section& section,
                                      const std::filesystem::path& data_dir) {
  DetectionConfig cfg;
  const std::string kind = section.get_choice("detector", "auto", {"auto", "yunet", "cascade"});
  cfg.detector = kind == "yunet"     ? DetectorKind::kYunet
                 : kind == "cascade" ? DetectorKind::kCascade
                                     : DetectorKind::kAuto;
  cfg.min_face_width_px =
      section.get_in_range<double>("min_face_width_px", cfg.min_face_width_px, 1.0, 10000.0);
  cfg.min_aspect = section.get_in_range<double>("min_aspect", cfg.min_aspect, 0.1, 10.0);
  cfg.max_aspect = section.get_in_range<double>("max_aspect", cfg.max_aspect, 0.1, 10.0);
  if (cfg.max_aspect <= cfg.min_aspect) {
    throw section.error("max_aspect", "must be greater than min_aspect");
  }
  cfg.max_faces = section.get_in_range<int>("max_faces", cfg.max_faces, 1, 1000);
  if (const auto y = section.optional_section("yunet")) {
    if (auto p = optional_data_path(*y, "model", data_dir)) cfg.yunet.model = *p;
    cfg.yunet.input_size_px =
        y->get_in_range<int>("input_size_px", cfg.yunet.input_size_px, 32, 4096);
    cfg.yunet.score_threshold =
        y->get_in_range<double>("score_threshold", cfg.yunet.score_threshold, 0.0, 100.0);
    cfg.yunet.nms_iou = y->get_in_range<double>("nms_iou", cfg.yunet.nms_iou, 0.0, 1.0);
    cfg.yunet.top_k = y->get_in_range<int>("top_k", cfg.yunet.top_k, 1, 10000);
    cfg.yunet.small_face_tiles = y->get<bool>("small_face_tiles", cfg.yunet.small_face_tiles);
    cfg.yunet.small_face_strategy =
        y->get_choice("small_face_strategy", "tiles", {"tiles", "tracked_mosaic"}) == "tiles"
            ? SmallFaceStrategy::kTiles
            : SmallFaceStrategy::kTrackedMosaic;
    cfg.yunet.small_face_score_threshold = y->get_in_range<double>(
        "small_face_score_threshold", cfg.yunet.small_face_score_threshold, 0.0, 100.0);
    cfg.yunet.small_face_max_px =
        y->get_in_range<double>("small_face_max_px", cfg.yunet.small_face_max_px, 8.0,
                                static_cast<double>(cfg.yunet.input_size_px) / 2.0);
  }
  if (const auto c = section.optional_section("cascade")) {
    if (auto p = optional_data_path(*c, "file", data_dir)) cfg.cascade.file = *p;
    cfg.cascade.scale_factor =
        c->get_in_range<double>("scale_factor", cfg.cascade.scale_factor, 1.001, 4.0);
    cfg.cascade.min_neighbors =
        c->get_in_range<int>("min_neighbors", cfg.cascade.min_neighbors, 0, 100);
    cfg.cascade.eye_row = c->get_in_range<double>("eye_row", cfg.cascade.eye_row, 0.0, 1.0);
    cfg.cascade.eye_left_col =
        c->get_in_range<double>("eye_left_col", cfg.cascade.eye_left_col, 0.0, 1.0);
    cfg.cascade.eye_right_col =
        c->get_in_range<double>("eye_right_col", cfg.cascade.eye_right_col, 0.0, 1.0);
    if (cfg.cascade.eye_right_col <= cfg.cascade.eye_left_col) {
      throw c->error("eye_right_col", "must be greater than eye_left_col");
    }
  }
  if (const auto s = section.optional_section("skin_check")) {
    cfg.skin.enabled = s->get<bool>("enabled", cfg.skin.enabled);
    cfg.skin.min_fraction = s->get_in_range<double>("min_fraction", cfg.skin.min_fraction, 0, 1);
    const auto range = [&](const char* key, double& lo, double& hi) {
      const auto v = s->get<std::vector<double>>(key, {lo, hi});
      if (v.size() != 2 || v[0] > v[1] || v[0] < 0 || v[1] > 255) {
        throw s->error(key, "expected [min, max] with 0 <= min <= max <= 255");
      }
      lo = v[0];
      hi = v[1];
    };
    range("cr", cfg.skin.cr_min, cfg.skin.cr_max);
    range("cb", cfg.skin.cb_min, cfg.skin.cb_max);
  }
  if (cfg.detector == DetectorKind::kYunet && !file_exists(cfg.yunet.model)) {
    throw section.error("detector", "yunet asked for, but its model '" + cfg.yunet.model.string() +
                                        "' does not exist");
  }
  return cfg;
}

std::unique_ptr<FaceDetector> make_face_detector(const DetectionConfig& cfg) {
  const bool yunet = cfg.detector == DetectorKind::kYunet ||
                     (cfg.detector == DetectorKind::kAuto && file_exists(cfg.yunet.model));
  if (yunet) return make_yunet_detector(cfg.yunet);
  if (!file_exists(cfg.cascade.file)) {
    throw std::runtime_error(
        "no face detector: the YuNet model '" + cfg.yunet.model.string() + "' and the cascade '" +
        cfg.cascade.file.string() +
        "' are both missing (the cascades come with the Debian package opencv-data)");
  }
  return make_cascade_detector(cfg.cascade);
}

double skin_fraction(const cv::Mat& image, const cv::Rect& box, const SkinCheckConfig& cfg) {
  if (image.channels() != 3) return 1.0;
  const cv::Rect r = box & cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() <= 0) return 0.0;
  cv::Mat ycrcb;
  cv::cvtColor(image(r), ycrcb, cv::COLOR_BGR2YCrCb);
  cv::Mat mask;
  cv::inRange(ycrcb, cv::Scalar(0, cfg.cr_min, cfg.cb_min), cv::Scalar(255, cfg.cr_max, cfg.cb_max),
              mask);
  return static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(r.area());
}

std::vector<FaceDetection> filter_detections(const cv::Mat& image, std::vector<FaceDetection> faces,
                                             const DetectionConfig& cfg) {
  std::vector<FaceDetection> kept;
  for (auto& f : faces) {
    if (f.box.width < cfg.min_face_width_px || f.box.width <= 0) continue;
    const double aspect = f.box.height / f.box.width;
    if (aspect < cfg.min_aspect || aspect > cfg.max_aspect) continue;
    if (cfg.skin.enabled &&
        skin_fraction(image, cv::Rect(f.box), cfg.skin) < cfg.skin.min_fraction) {
      continue;
    }
    kept.push_back(std::move(f));
  }
  if (static_cast<int>(kept.size()) > cfg.max_faces) {
    std::stable_sort(kept.begin(), kept.end(), [](const FaceDetection& a, const FaceDetection& b) {
      return a.box.width > b.box.width;
    });
    kept.resize(static_cast<std::size_t>(cfg.max_faces));
  }
  return kept;
}

}  // namespace sigtrack::vision

// YuNet (Yu et al., libfacedetection) through cv::FaceDetectorYN: boxes, five landmarks, a score.

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <stdexcept>
#include <system_error>

#include "sigtrack/vision/face_detector.hpp"

namespace sigtrack::vision {
namespace {

// A detection inside a tile that touches a tile edge lying inside the frame is a face cut by
// the tile; the overlapping neighbour sees it whole.
constexpr float kTileEdgeMargin_px = 2.0f;
// A box mostly inside a better one (a part of a face found as a face) is dropped.
constexpr float kContainedFraction = 0.5f;

std::vector<int> tile_starts(int length, int tile, double overlap) {
  if (length <= tile) return {};
  const int n = static_cast<int>(std::ceil((length - overlap) / (tile - overlap)));
  std::vector<int> starts;
  for (int i = 0; i < n; ++i) {
    starts.push_back(n == 1 ? 0 : static_cast<int>(std::lround(i * (length - tile) / (n - 1.0))));
  }
  return starts;
}

class YunetDetector final : public FaceDetector {
 public:
  explicit YunetDetector(const YunetConfig& cfg) : cfg_(cfg) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(cfg.model, ec)) {
      throw std::runtime_error("YuNet model '" + cfg.model.string() + "' does not exist");
    }
    try {
      net_ = cv::FaceDetectorYN::create(
          cfg.model.string(), "", cv::Size(cfg.input_size_px, cfg.input_size_px),
          static_cast<float>(cfg.score_threshold), static_cast<float>(cfg.nms_iou), cfg.top_k);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("cannot load the YuNet model '" + cfg.model.string() +
                               "': " + e.what());
    }
    if (net_.empty()) throw std::runtime_error("cannot load the YuNet model " + cfg.model.string());
    input_.create(cfg.input_size_px, cfg.input_size_px, CV_8UC3);
  }

  std::vector<FaceDetection> detect(const cv::Mat& image) override {
    if (image.empty()) return {};
    cv::Mat bgr;
    if (image.channels() == 1) {
      cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    } else {
      bgr = image;
    }
    const int s = cfg_.input_size_px;
    std::vector<FaceDetection> all;
    // The whole frame, scaled to fit the input (top-left, the rest black).
    const double scale = static_cast<double>(s) / std::max(bgr.cols, bgr.rows);
    input_.setTo(cv::Scalar::all(0));
    cv::Mat fitted;
    cv::resize(bgr, fitted, cv::Size(), scale, scale,
               scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const cv::Rect fit_roi(0, 0, std::min(fitted.cols, s), std::min(fitted.rows, s));
    fitted(fit_roi).copyTo(input_(fit_roi));
    run(input_, scale, cv::Point2f(0, 0), nullptr, all);
    // Full-resolution tiles for the small faces.
    if (cfg_.small_face_tiles && scale < 1.0) {
      const auto xs = tile_starts(bgr.cols, s, cfg_.small_face_max_px);
      auto ys = tile_starts(bgr.rows, s, cfg_.small_face_max_px);
      std::vector<int> xs_all = xs.empty() ? std::vector<int>{0} : xs;
      std::vector<int> ys_all = ys.empty() ? std::vector<int>{0} : ys;
      for (int y : ys_all) {
        for (int x : xs_all) {
          const cv::Rect tile(x, y, std::min(s, bgr.cols - x), std::min(s, bgr.rows - y));
          input_.setTo(cv::Scalar::all(0));
          bgr(tile).copyTo(input_(cv::Rect(0, 0, tile.width, tile.height)));
          run(input_, 1.0, cv::Point2f(static_cast<float>(x), static_cast<float>(y)), &tile, all,
              bgr.size());
        }
      }
    }
    return suppress(std::move(all));
  }

  std::string describe() const override {
    return "YuNet " + cfg_.model.filename().string() + " (" + std::to_string(cfg_.input_size_px) +
           " px input, score >= " + std::to_string(cfg_.score_threshold) +
           (cfg_.small_face_tiles
                ? ", full-resolution tiles for faces < " +
                      std::to_string(static_cast<int>(cfg_.small_face_max_px)) + " px"
                : "") +
           ")";
  }
  DetectorKind kind() const override { return DetectorKind::kYunet; }

 private:
  void run(const cv::Mat& input, double scale, cv::Point2f offset, const cv::Rect* tile,
           std::vector<FaceDetection>& out, cv::Size frame = {}) {
    cv::Mat faces;
    net_->detect(input, faces);
    for (int i = 0; i < faces.rows; ++i) {
      const float* r = faces.ptr<float>(i);
      const auto inv = static_cast<float>(1.0 / scale);
      FaceDetection d;
      d.box = cv::Rect2f(r[0] * inv + offset.x, r[1] * inv + offset.y, r[2] * inv, r[3] * inv);
      d.score = r[14];
      if (tile != nullptr) {
        if (d.box.width >= cfg_.small_face_max_px || d.score < cfg_.small_face_score_threshold) {
          continue;
        }
        const float left = tile->x > 0 ? kTileEdgeMargin_px : -1e9f;
        const float top = tile->y > 0 ? kTileEdgeMargin_px : -1e9f;
        const float right = tile->x + tile->width < frame.width ? kTileEdgeMargin_px : -1e9f;
        const float bottom = tile->y + tile->height < frame.height ? kTileEdgeMargin_px : -1e9f;
        if (d.box.x < tile->x + left || d.box.y < tile->y + top ||
            d.box.x + d.box.width > tile->x + tile->width - right ||
            d.box.y + d.box.height > tile->y + tile->height - bottom) {
          continue;
        }
      }
      std::array<cv::Point2f, 5> lm;
      for (int k = 0; k < 5; ++k) {
        lm[static_cast<std::size_t>(k)] =
            cv::Point2f(r[4 + 2 * k] * inv + offset.x, r[5 + 2 * k] * inv + offset.y);
      }
      d.landmarks = lm;
      d.eyes = EyePair{lm[0], lm[1]};
      if (d.eyes.image_left.x > d.eyes.image_right.x)
        std::swap(d.eyes.image_left, d.eyes.image_right);
      d.eyes_from_landmarks = true;
      out.push_back(std::move(d));
    }
  }

  std::vector<FaceDetection> suppress(std::vector<FaceDetection> all) const {
    std::stable_sort(all.begin(), all.end(), [](const FaceDetection& a, const FaceDetection& b) {
      return a.score > b.score;
    });
    std::vector<FaceDetection> kept;
    for (auto& d : all) {
      bool keep = true;
      for (const auto& k : kept) {
        const float inter = (d.box & k.box).area();
        const float uni = d.box.area() + k.box.area() - inter;
        if ((uni > 0 && inter / uni > cfg_.nms_iou) || inter > kContainedFraction * d.box.area()) {
          keep = false;
          break;
        }
      }
      if (keep) kept.push_back(std::move(d));
    }
    return kept;
  }

  YunetConfig cfg_;
  cv::Ptr<cv::FaceDetectorYN> net_;
  cv::Mat input_;
};

}  // namespace

std::unique_ptr<FaceDetector> make_yunet_detector(const YunetConfig& cfg) {
  return std::make_unique<YunetDetector>(cfg);
}

}  // namespace sigtrack::vision

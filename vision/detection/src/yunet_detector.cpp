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
    // Full-resolution tiles (or the tracked mosaic) for the small faces.
    if (cfg_.small_face_tiles && scale < 1.0) {
      const bool new_stream = bgr.size() != last_size_;
      if (cfg_.small_face_strategy == SmallFaceStrategy::kTiles || new_stream) {
        all_tiles(bgr, all);
      } else {
        mosaic(bgr, all);
      }
    }
    auto kept = suppress(std::move(all));
    last_size_ = bgr.size();
    tracked_.clear();
    for (const auto& d : kept) {
      if (d.box.width < cfg_.small_face_max_px) tracked_.push_back(d.box);
    }
    return kept;
  }

  void reset() override {
    last_size_ = {};
    tracked_.clear();
    next_scan_ = 0;
  }

  std::string describe() const override {
    return "YuNet " + cfg_.model.filename().string() + " (" + std::to_string(cfg_.input_size_px) +
           " px input, score >= " + std::to_string(cfg_.score_threshold) +
           (cfg_.small_face_tiles
                ? std::string(cfg_.small_face_strategy == SmallFaceStrategy::kTiles
                                  ? ", full-resolution tiles"
                                  : ", tracked full-resolution mosaic") +
                      " for faces < " + std::to_string(static_cast<int>(cfg_.small_face_max_px)) +
                      " px"
                : "") +
           ")";
  }
  DetectorKind kind() const override { return DetectorKind::kYunet; }

 private:
  void all_tiles(const cv::Mat& bgr, std::vector<FaceDetection>& all) {
    const int s = cfg_.input_size_px;
    const auto xs = tile_starts(bgr.cols, s, cfg_.small_face_max_px);
    const auto ys = tile_starts(bgr.rows, s, cfg_.small_face_max_px);
    const std::vector<int> xs_all = xs.empty() ? std::vector<int>{0} : xs;
    const std::vector<int> ys_all = ys.empty() ? std::vector<int>{0} : ys;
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

  // One inference on a 2 x 2 mosaic of full-resolution windows, each half the input wide: one
  // centred on each small face of the last frame (at most 4), the other cells the next windows
  // of a scan over the frame (windows overlapping by small_face_max_px, so every small face is
  // whole in one of them). A face is kept only from the cell whose window holds it whole.
  void mosaic(const cv::Mat& bgr, std::vector<FaceDetection>& all) {
    const int cell = cfg_.input_size_px / 2;
    if (scan_size_ != bgr.size()) {
      scan_.clear();
      auto xs = tile_starts(bgr.cols, cell, cfg_.small_face_max_px);
      auto ys = tile_starts(bgr.rows, cell, cfg_.small_face_max_px);
      if (xs.empty()) xs = {0};
      if (ys.empty()) ys = {0};
      for (int y : ys) {
        for (int x : xs) {
          scan_.emplace_back(x, y, std::min(cell, bgr.cols - x), std::min(cell, bgr.rows - y));
        }
      }
      scan_size_ = bgr.size();
      next_scan_ = 0;
    }
    std::vector<cv::Rect> windows;
    for (const auto& box : tracked_) {
      if (windows.size() == 4) break;
      const cv::Point2f c(box.x + box.width / 2, box.y + box.height / 2);
      bool covered = false;  // already whole in a window of an earlier face
      for (const auto& w : windows) {
        covered =
            covered || (box.x >= w.x + kTileEdgeMargin_px && box.y >= w.y + kTileEdgeMargin_px &&
                        box.x + box.width <= w.x + w.width - kTileEdgeMargin_px &&
                        box.y + box.height <= w.y + w.height - kTileEdgeMargin_px);
      }
      if (covered) continue;
      const int x = std::clamp(static_cast<int>(std::lround(c.x)) - cell / 2, 0,
                               std::max(0, bgr.cols - cell));
      const int y = std::clamp(static_cast<int>(std::lround(c.y)) - cell / 2, 0,
                               std::max(0, bgr.rows - cell));
      windows.emplace_back(x, y, std::min(cell, bgr.cols - x), std::min(cell, bgr.rows - y));
    }
    const std::size_t n_tracked = windows.size();
    for (std::size_t i = 0; windows.size() < 4 && i < scan_.size(); ++i) {
      windows.push_back(scan_[next_scan_]);
      next_scan_ = (next_scan_ + 1) % scan_.size();
    }
    input_.setTo(cv::Scalar::all(0));
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const cv::Rect& w = windows[i];
      const cv::Point at(static_cast<int>(i % 2) * cell, static_cast<int>(i / 2) * cell);
      bgr(w).copyTo(input_(cv::Rect(at.x, at.y, w.width, w.height)));
    }
    cv::Mat faces;
    net_->detect(input_, faces);
    for (int r = 0; r < faces.rows; ++r) {
      const float* f = faces.ptr<float>(r);
      const float cx = f[0] + f[2] / 2, cy = f[1] + f[3] / 2;
      const auto i = static_cast<std::size_t>(std::clamp(static_cast<int>(cy) / cell, 0, 1) * 2 +
                                              std::clamp(static_cast<int>(cx) / cell, 0, 1));
      if (i >= windows.size()) continue;
      const cv::Rect& w = windows[i];
      const cv::Point2f at(static_cast<float>(i % 2) * cell, static_cast<float>(i / 2) * cell);
      // Whole inside the window's part of its cell (edges on the frame border excepted).
      const float left = w.x > 0 ? kTileEdgeMargin_px : -1e9f;
      const float top = w.y > 0 ? kTileEdgeMargin_px : -1e9f;
      const float right = w.x + w.width < bgr.cols ? kTileEdgeMargin_px : -1e9f;
      const float bottom = w.y + w.height < bgr.rows ? kTileEdgeMargin_px : -1e9f;
      // Cell edges inside the mosaic always count: the neighbour cell is another place.
      const float cl = std::max(left, at.x > 0 ? kTileEdgeMargin_px : left);
      const float ct = std::max(top, at.y > 0 ? kTileEdgeMargin_px : top);
      if (f[0] < at.x + cl || f[1] < at.y + ct || f[0] + f[2] > at.x + w.width - right ||
          f[1] + f[3] > at.y + w.height - bottom) {
        continue;
      }
      // Hysteresis: in a window on a face of the last frame the detector's own threshold is
      // enough (the face was seen there already); a scan cell needs the tiles' stricter one.
      const double threshold =
          i < n_tracked ? cfg_.score_threshold : cfg_.small_face_score_threshold;
      if (f[2] >= cfg_.small_face_max_px || f[14] < threshold) continue;
      append(f, 1.0, cv::Point2f(static_cast<float>(w.x) - at.x, static_cast<float>(w.y) - at.y),
             all);
    }
  }

  void append(const float* r, double scale, cv::Point2f offset, std::vector<FaceDetection>& out) {
    const auto inv = static_cast<float>(1.0 / scale);
    FaceDetection d;
    d.box = cv::Rect2f(r[0] * inv + offset.x, r[1] * inv + offset.y, r[2] * inv, r[3] * inv);
    d.score = r[14];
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
  // Tracked mosaic: the last frame's size and small faces, the scan windows and the next one.
  cv::Size last_size_;
  std::vector<cv::Rect2f> tracked_;
  std::vector<cv::Rect> scan_;
  cv::Size scan_size_;
  std::size_t next_scan_ = 0;
};

}  // namespace

std::unique_ptr<FaceDetector> make_yunet_detector(const YunetConfig& cfg) {
  return std::make_unique<YunetDetector>(cfg);
}

}  // namespace sigtrack::vision

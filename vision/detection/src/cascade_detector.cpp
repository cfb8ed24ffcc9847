// OpenCV's boosted cascades (Viola-Jones Haar, or LBP) from the Debian package opencv-data: the
// fallback when no YuNet model is present. No landmarks: the eyes are placed in the box.

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <stdexcept>
#include <system_error>

#include "sigtrack/vision/face_detector.hpp"

namespace sigtrack::vision {
namespace {

class CascadeDetector final : public FaceDetector {
 public:
  explicit CascadeDetector(const CascadeConfig& cfg) : cfg_(cfg) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(cfg.file, ec)) {
      throw std::runtime_error("face cascade '" + cfg.file.string() +
                               "' does not exist (Debian package opencv-data)");
    }
    if (!cascade_.load(cfg.file.string())) {
      throw std::runtime_error("cannot load the face cascade '" + cfg.file.string() + "'");
    }
  }

  std::vector<FaceDetection> detect(const cv::Mat& image) override {
    if (image.empty()) return {};
    cv::Mat grey;
    if (image.channels() == 3) {
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = image;
    }
    cv::equalizeHist(grey, grey_);
    std::vector<cv::Rect> boxes;
    std::vector<int> neighbours;
    cascade_.detectMultiScale(grey_, boxes, neighbours, cfg_.scale_factor, cfg_.min_neighbors);
    std::vector<FaceDetection> out;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      FaceDetection d;
      d.box = cv::Rect2f(boxes[i]);
      d.score = static_cast<float>(neighbours[i]);
      const float row = d.box.y + static_cast<float>(cfg_.eye_row) * d.box.height;
      d.eyes.image_left = {d.box.x + static_cast<float>(cfg_.eye_left_col) * d.box.width, row};
      d.eyes.image_right = {d.box.x + static_cast<float>(cfg_.eye_right_col) * d.box.width, row};
      out.push_back(d);
    }
    std::stable_sort(out.begin(), out.end(), [](const FaceDetection& a, const FaceDetection& b) {
      return a.score > b.score;
    });
    return out;
  }

  std::string describe() const override {
    return "cascade " + cfg_.file.filename().string() + " (scale " +
           std::to_string(cfg_.scale_factor) + ", " + std::to_string(cfg_.min_neighbors) +
           " neighbours)";
  }
  DetectorKind kind() const override { return DetectorKind::kCascade; }

 private:
  CascadeConfig cfg_;
  cv::CascadeClassifier cascade_;
  cv::Mat grey_;
};

}  // namespace

std::unique_ptr<FaceDetector> make_cascade_detector(const CascadeConfig& cfg) {
  return std::make_unique<CascadeDetector>(cfg);
}

}  // namespace sigtrack::vision

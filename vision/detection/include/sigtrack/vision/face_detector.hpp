#pragma once
// Face detection (paper 1 §4.2, paper 2 §3.2): several faces per frame, boxes smaller than a set
// size discarded, the paper's skin-colour extraction as an optional check on colour input.
//
// The paper combines skin-colour extraction, correlation-based matching and multiple-scale
// images (Hidai et al. 2000). Today a small CNN does better on every count, so the detector is
// YuNet (libfacedetection, through cv::FaceDetectorYN) when its model file is present, and
// OpenCV's Haar/LBP cascades (Debian opencv-data) otherwise. "Multiple scale": the YuNet model
// bundled here takes a fixed 320 x 320 input, so the whole frame is seen once scaled to fit and,
// for frames larger than the input, again at full resolution in overlapping tiles that keep
// only small faces (a face 25 px wide at 3 m is 12 px in the scaled view: too small for YuNet).
//
// Detectors load model files (their only I/O) when made; detect() is pure but for the YuNet
// detector's tracked mosaic, which remembers the last frame's small faces. Not thread-safe
// (cv::dnn nets keep state): one detector per thread.

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_types.hpp"

namespace sigtrack::vision {

enum class DetectorKind { kAuto, kYunet, kCascade };

enum class SmallFaceStrategy { kTiles, kTrackedMosaic };

struct YunetConfig {
  std::filesystem::path model;  // the ONNX file; empty or missing means "not available"
  int input_size_px = 320;      // the model's fixed input (DATA.md)
  double score_threshold = 0.9;
  double nms_iou = 0.3;
  int top_k = 50;
  // Full-resolution tiles for small faces: on frames larger than the input, boxes narrower than
  // small_face_max_px found in tiles (overlapping by at least that much) are added. Off: one
  // pass only (about 6 times faster at 640 x 480, faces beyond about 2.3 m are missed).
  bool small_face_tiles = true;
  // How the small faces are looked for (with small_face_tiles on):
  //   kTiles: every frame in all the full-resolution tiles (7 inferences at 640 x 480);
  //   kTrackedMosaic: one more inference a frame, a 2 x 2 mosaic of full-resolution windows half
  //     the input wide: first one centred on each small face of the previous frame (tracking),
  //     the remaining cells scan the frame in turn; the first frame of a stream (and after
  //     reset()) is searched with all the tiles.
  SmallFaceStrategy small_face_strategy = SmallFaceStrategy::kTiles;
  double small_face_max_px = 64;
  // Tiles see bits of textures and of large faces at full resolution: their boxes must score
  // this much (ours: on simulator video, small faces in tiles score 1.6-3, false ones <= 0.95).
  double small_face_score_threshold = 1.2;
};

struct CascadeConfig {
  std::filesystem::path file;  // an OpenCV cascade XML (Haar or LBP)
  double scale_factor = 1.1;
  int min_neighbors = 4;
  // Where the eyes sit in a cascade's box (fractions of its width and height): cascades give no
  // landmarks, the crop is aligned on these.
  double eye_row = 0.38;
  double eye_left_col = 0.30;
  double eye_right_col = 0.70;
};

// The paper's skin-colour extraction as a check: the share of a box's pixels whose YCrCb colour
// lies in the skin range (Chai & Ngan 1999). Only on colour frames (a grey frame passes).
struct SkinCheckConfig {
  bool enabled = false;
  double min_fraction = 0.25;
  double cr_min = 133, cr_max = 173;
  double cb_min = 77, cb_max = 127;
};

struct DetectionConfig {
  DetectorKind detector = DetectorKind::kAuto;
  YunetConfig yunet;
  CascadeConfig cascade;
  SkinCheckConfig skin;
  double min_face_width_px = 16;  // smaller boxes are discarded
  // A face box's height / width must lie in this range (rejects half faces cut by a tile).
  double min_aspect = 0.9;
  double max_aspect = 1.7;
  int max_faces = 10;  // the largest are kept
};

// Reads the `detection` section (paths relative to the file; `$SIG_DATA_DIR/...` under
// data_dir).
DetectionConfig load_detection_config(const config::Section& section,
                                      const std::filesystem::path& data_dir);

class FaceDetector {
 public:
  virtual ~FaceDetector();
  // Faces in a BGR (or grey) frame, before filtering, best first.
  virtual std::vector<FaceDetection> detect(const cv::Mat& image) = 0;
  virtual std::string describe() const = 0;
  virtual DetectorKind kind() const = 0;
  // Forgets what earlier frames showed (detectors that track across frames): call before a frame
  // unrelated to the last one (a still image, another stream).
  virtual void reset() {}
};

// YuNet when cfg asks for it or (kAuto) its model file exists, else the cascade. Throws
// std::runtime_error naming the file when the chosen detector cannot be loaded.
std::unique_ptr<FaceDetector> make_face_detector(const DetectionConfig& cfg);
std::unique_ptr<FaceDetector> make_yunet_detector(const YunetConfig& cfg);
std::unique_ptr<FaceDetector> make_cascade_detector(const CascadeConfig& cfg);

// Share of the box's pixels in the skin range; 1 for a grey image (nothing to check).
double skin_fraction(const cv::Mat& image, const cv::Rect& box, const SkinCheckConfig& cfg);

// Drops boxes smaller than min_face_width_px, of implausible aspect, failing the skin check
// (when enabled), and beyond max_faces (keeping the widest).
std::vector<FaceDetection> filter_detections(const cv::Mat& image, std::vector<FaceDetection> faces,
                                             const DetectionConfig& cfg);

}  // namespace sigtrack::vision

#pragma once
// The Vision module's algorithm, frames in and face events out (paper 1 §4.2, paper 2 §3.2):
//   detection (YuNet or cascade; small boxes, implausible shapes and, optionally, non-skin
//   colours dropped) -> for each face: aligned crop -> Online LDA identification (5-best with
//   P_v, unknown) -> localization (distance, azimuth, elevation)
//   -> one FaceFrame per processed frame, stamped with the frame's capture time.
// No sockets, no files, no threads: the node's main feeds it frames and database changes.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sources/video_source.hpp"
#include "sigtrack/vision/face_database.hpp"
#include "sigtrack/vision/face_detector.hpp"
#include "sigtrack/vision/face_identifier.hpp"
#include "sigtrack/vision/face_localizer.hpp"

namespace sigtrack::vision {

struct DatabaseConfig {
  std::optional<std::filesystem::path> path;  // --db overrides
  double poll_interval_ms = 1000.0;           // the node looks for changes this often
};

// What a live camera (camera:N, v4l2:/dev/videoN) is asked for through VideoCapture's
// properties; unset = the device's current mode. The driver grants its nearest mode.
struct CaptureConfig {
  std::optional<int> width_px;
  std::optional<int> height_px;
  std::optional<double> fps;
};

struct VisionConfig {
  double frame_rate_hz = 30.0;  // inputs that carry no rate (image folders) are played at it
  double still_padding = 0.2;   // enrolment from still images: see still_face_crop()
  int opencv_threads = 1;       // OpenCV's worker threads (the node shares the CPU; main sets it)
  CaptureConfig capture;
  DetectionConfig detection;
  LocalizationConfig localization;
  IdentificationConfig identification;
  DatabaseConfig database;
};

// Reads the `face` section of config/face.yaml.
VisionConfig load_vision_config(const config::Section& face, const std::filesystem::path& data_dir);

// Puts the capture request into `options` when `scheme` is a live camera (camera:, v4l2:); other
// inputs are left alone (a file's size is its own, and options.fps would override its rate).
void apply_capture_config(const CaptureConfig& capture, sources::InputUri::Scheme scheme,
                          sources::VideoSourceOptions& options);

// What the crops of a database must have been made with for this configuration.
std::string crop_description(const CropConfig& crop);
// An empty database for this configuration.
FaceDatabase empty_database(const CropConfig& crop);
// Throws FaceDatabaseError when the database's crops were made with other settings.
void check_database_crops(const FaceDatabase& db, const CropConfig& crop);

// The aligned crop of the largest face in a still image (enrolment), or nothing when no face is
// found. The image is first padded by `padding` of its smaller side (edge pixels repeated), so a
// face that fills a portrait (the ORL images) is not cut by the border.
std::optional<cv::Mat> still_face_crop(const cv::Mat& image, FaceDetector& detector,
                                       const VisionConfig& cfg);

struct VisionStats {
  std::uint64_t frames = 0;
  std::uint64_t faces = 0;
  std::uint64_t unknown_faces = 0;
  std::uint64_t discarded_boxes = 0;  // too small, wrong shape, not skin-coloured
  std::uint64_t enrolled_crops = 0;   // learnt online after the start
};

// A face of the last frame with its crop (for enrolling people who were unknown).
struct ProcessedFace {
  FaceDetection detection;
  cv::Mat crop;
  Identification identification;
  FaceLocation location;
};

class FacePipeline {
 public:
  // `intrinsics`: a calibration for the localizer (else the nominal field of view).
  FacePipeline(VisionConfig cfg, std::unique_ptr<FaceDetector> detector,
               std::optional<CameraIntrinsics> intrinsics = std::nullopt);

  // One face event for a frame (BGR or grey). header.capture_time_ns = local_capture_time_ns =
  // capture_time_ns; the node restamps it for the network.
  v1::FaceFrame process(const cv::Mat& image, clock::Nanos capture_time_ns,
                        std::uint64_t frame_index);
  const std::vector<ProcessedFace>& last_faces() const { return last_faces_; }

  // Makes the enrolled people those of `db`: crops added since the last call are learnt online
  // (the paper's on-line learning); anything else (people removed, crops changed) rebuilds the
  // model. Throws FaceDatabaseError when the database was made with other crop settings.
  // Returns the number of crops learnt online (or rebuilt).
  std::size_t use_database(const FaceDatabase& db);
  // Learns one crop of `name` online (and keeps it in database(), for saving).
  void enroll(const std::string& name, const cv::Mat& crop);
  const FaceDatabase& database() const { return db_; }

  const FaceIdentifier& identifier() const { return identifier_; }
  const FaceDetector& detector() const { return *detector_; }
  // Null before the first frame (the localizer needs the frame size).
  const FaceLocalizer* localizer() const { return localizer_ ? &*localizer_ : nullptr; }
  const VisionConfig& config() const { return cfg_; }
  const VisionStats& stats() const { return stats_; }

 private:
  VisionConfig cfg_;
  std::unique_ptr<FaceDetector> detector_;
  std::optional<CameraIntrinsics> intrinsics_;
  std::optional<FaceLocalizer> localizer_;
  cv::Size localizer_size_;
  FaceIdentifier identifier_;
  FaceDatabase db_;
  std::vector<ProcessedFace> last_faces_;
  VisionStats stats_;
};

}  // namespace sigtrack::vision

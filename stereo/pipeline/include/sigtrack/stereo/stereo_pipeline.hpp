#pragma once
// Frame pairs in, stereo vision events out (paper 2 §3.4): rectify, disparity (DM_2D, Eq. 8),
// column median (DM_1D, Eq. 9–10), lengthwise objects, centre of gravity, triangulation; one
// v1::StereoFrame per pair holding every object, stamped with the pair's capture time.

#include <cstdint>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/stereo/calibration.hpp"
#include "sigtrack/stereo/disparity.hpp"
#include "sigtrack/stereo/objects.hpp"

namespace sigtrack::stereo {

// Everything `stereo:` in config/stereo.yaml holds.
struct StereoConfig {
  RigConfig rig;
  DisparityConfig disparity;
  ObjectsConfig objects;
  ChessboardOptions chessboard;  // `sig-stereo calibrate`
  AffineOptions affine;          // `sig-stereo calibrate --affine`
};

// Reads the `stereo` section; a relative rig.calibration_file is relative to the file.
StereoConfig load_stereo_config(const config::Section& stereo);

// The calibration the pipeline runs with: the configured file, else the fallback rig
// (ideal or affine) for images of `image_size`. Throws CalibrationError for a missing or bad
// file.
StereoCalibration resolve_calibration(const RigConfig& rig, cv::Size image_size);

class StereoPipeline {
 public:
  StereoPipeline(const StereoConfig& config, StereoCalibration calibration);

  // One pair → one event (header: capture times only; the node fills in name and sequence).
  // Throws std::invalid_argument when the images do not match each other or the calibration.
  v1::StereoFrame process(const cv::Mat& left, const cv::Mat& right, clock::Nanos capture_time_ns,
                          std::uint64_t frame_index);
  v1::StereoFrame process(const sources::StereoFramePair& pair) {
    return process(pair.left, pair.right, pair.capture_time_ns, pair.index);
  }

  // The last pair's intermediate results (for tests, the viewer and debugging).
  const cv::Mat& rectified_left() const { return left_rect_; }
  const cv::Mat& rectified_right() const { return right_rect_; }
  const cv::Mat& disparity() const { return disparity_; }
  const std::vector<LengthwiseObject>& objects() const { return objects_; }
  const ObjectsTrace& trace() const { return trace_; }

  const Rectifier& rectifier() const { return rectifier_; }
  const RectifiedRig& rig() const { return rectifier_.rig(); }
  std::string describe() const;

  struct Stats {
    std::uint64_t pairs = 0;
    std::uint64_t objects = 0;
    std::uint64_t pairs_with_objects = 0;
  };
  const Stats& stats() const { return stats_; }

 private:
  StereoConfig config_;
  Rectifier rectifier_;
  DisparityMatcher matcher_;
  cv::Mat left_rect_, right_rect_, disparity_;
  std::vector<LengthwiseObject> objects_;
  ObjectsTrace trace_;
  Stats stats_;
};

// The event for a set of objects (the pipeline's output format, for tests and tools).
v1::StereoObject to_message(const LengthwiseObject& object);

}  // namespace sigtrack::stereo

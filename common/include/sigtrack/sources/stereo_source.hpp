#pragma once
// Stereo-pair input behind one interface. Built in: pair:LEFT,RIGHT where each side is any input
// open_video_source() opens (a video file, an image folder; cameras once registered); frames are
// paired by index; sbs:INPUT, one side-by-side camera (or its recording) whose frames are split
// into their left and right halves. sim: (the simulator) registers itself with register_stereo_backend().

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/video_source.hpp"

namespace sigtrack::sources {

struct StereoFramePair {
  clock::Nanos capture_time_ns = 0;  // the left camera's: it is the rig's reference
  std::uint64_t index = 0;
  cv::Mat left, right;
};

// The same knobs as for one camera, applied to both sides (each side keeps its own sidecar).
using StereoSourceOptions = VideoSourceOptions;

class StereoSource {
 public:
  virtual ~StereoSource();
  // The next pair; std::nullopt when both sides end together. One side ending first, or frames
  // of different sizes, is a SourceError.
  virtual std::optional<StereoFramePair> read() = 0;
  virtual double fps() const = 0;
  virtual cv::Size size() const = 0;  // of each image
  virtual std::string describe() const = 0;
};

std::unique_ptr<StereoSource> open_stereo_source(const InputUri& uri,
                                                 const StereoSourceOptions& options,
                                                 clock::Clock& clock);

using StereoBackendFactory = std::function<std::unique_ptr<StereoSource>(
    const InputUri&, const StereoSourceOptions&, clock::Clock&)>;

StereoBackendFactory register_stereo_backend(InputUri::Scheme scheme, StereoBackendFactory factory);
bool has_stereo_backend(InputUri::Scheme scheme);

}  // namespace sigtrack::sources

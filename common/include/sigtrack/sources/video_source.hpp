#pragma once
// Camera input behind one interface, one backend per scheme. Built in: file: (a video file through
// cv::VideoCapture) and images: (a folder of still images). camera:/v4l2: (sig-face) and sim:
// (the simulator) register themselves with register_video_backend().
//
// Capture times, source time base: start + index / fps, where start = 0 or the sidecar's
// start_time_ns and a sidecar's frame_times_ns, when given, replace index / fps
// (see recording_time.hpp).

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sources {

struct VideoFrame {
  clock::Nanos capture_time_ns = 0;
  std::uint64_t index = 0;  // 0 for the first frame of the stream
  cv::Mat image;            // 8-bit BGR unless imread_flags asked otherwise (image folders)
};

inline constexpr double kDefaultImageFolderFps = 10.0;

struct VideoSourceOptions {
  Pace pace = Pace::kFast;
  // Frame rate of inputs that carry none (images:, default kDefaultImageFolderFps); for a video
  // file it overrides the container's rate (for files whose header is wrong).
  std::optional<double> fps;
  // Capture time of the first frame; overrides the sidecar. Recordings only.
  std::optional<clock::Nanos> start_time_ns;
  // Polled while a read waits for start_time_ns (up to kMaxStartHoldNs, recorder.hpp): when it
  // says stop (a node told to shut down), that read returns end of stream at once. Null: wait.
  std::function<bool()> stop_requested;
  // Video files: take capture times from the container's presentation times
  // (CAP_PROP_POS_MSEC) instead of index / fps, for variable-frame-rate recordings.
  bool use_container_timestamps = false;
  // Image folders: how cv::imread decodes each file.
  int imread_flags = cv::IMREAD_COLOR;
  // Live cameras (camera:, v4l2:): the capture size asked of the device (CAP_PROP_FRAME_WIDTH /
  // _HEIGHT; the driver picks its nearest mode, size() tells the one granted); unset = the
  // device's current mode. The frame rate asked is `fps`.
  std::optional<int> capture_width_px;
  std::optional<int> capture_height_px;
};

class VideoSource {
 public:
  virtual ~VideoSource();
  // The next frame; std::nullopt at end of stream. Blocks for live sources and, with
  // Pace::kRealtime, until the frame's time has passed since the first frame was read.
  virtual std::optional<VideoFrame> read() = 0;
  virtual double fps() const = 0;
  // Every frame has this size (a frame of another size is a SourceError).
  virtual cv::Size size() const = 0;
  virtual std::string describe() const = 0;
};

// Throws SourceError when no backend for uri.scheme is built in this build or the input cannot
// be opened.
std::unique_ptr<VideoSource> open_video_source(const InputUri& uri,
                                               const VideoSourceOptions& options,
                                               clock::Clock& clock);

using VideoBackendFactory = std::function<std::unique_ptr<VideoSource>(
    const InputUri&, const VideoSourceOptions&, clock::Clock&)>;

// As register_audio_backend(): installs or (empty factory) removes; returns the replaced one.
VideoBackendFactory register_video_backend(InputUri::Scheme scheme, VideoBackendFactory factory);
bool has_video_backend(InputUri::Scheme scheme);

}  // namespace sigtrack::sources

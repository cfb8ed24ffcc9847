// camera:N and v4l2:/dev/videoN: a live camera through cv::VideoCapture's V4L2 backend
// (sig-face, issue 5).
//
// A live camera has no end: read() blocks for the next frame and throws SourceError when the
// device stops delivering (unplugged, taken by another program); the node then reopens it with
// back-off. Frames are stamped with the injected clock when the grab returns (V4L2's buffer
// times are on the kernel's CLOCK_MONOTONIC, which the injected clock need not be). Pace does
// not apply. VideoSourceOptions::capture_width_px / _height_px and fps are asked of the device
// (unset: its current mode); the size granted is that of the first frame.

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <opencv2/videoio.hpp>
#include <string>

#include "details/video_backends.hpp"

namespace sigtrack::sources::details {
namespace {

// One frame is enough buffering for a tracker: older frames only add latency.
constexpr double kCaptureBufferFrames = 1;

class OpencvCameraSource final : public VideoSource {
 public:
  OpencvCameraSource(const InputUri& uri, const VideoSourceOptions& options, clock::Clock& clock)
      : text_(uri.text), clock_(&clock) {
    const std::string device =
        uri.scheme == InputUri::Scheme::kCamera ? "/dev/video" + uri.target : uri.target;
    struct stat st {};
    if (::stat(device.c_str(), &st) != 0) {
      throw SourceError(text_ + ": no camera at " + device + " (" + std::strerror(errno) + ")");
    }
    if (!S_ISCHR(st.st_mode)) {
      throw SourceError(text_ + ": " + device + " is not a video device (not a character device)");
    }
    bool opened = false;
    try {
      opened = uri.scheme == InputUri::Scheme::kCamera
                   ? capture_.open(std::stoi(uri.target), cv::CAP_V4L2)
                   : capture_.open(device, cv::CAP_V4L2);
    } catch (const cv::Exception& e) {
      throw SourceError(text_ + ": OpenCV cannot open " + device + ": " + e.what());
    }
    if (!opened || !capture_.isOpened()) {
      throw SourceError(text_ + ": " + device +
                        " does not open as a V4L2 camera (busy, or not a capture device)");
    }
    capture_.set(cv::CAP_PROP_BUFFERSIZE, kCaptureBufferFrames);
    // Size before rate: V4L2 drivers list the rates per frame size.
    if (options.capture_width_px) capture_.set(cv::CAP_PROP_FRAME_WIDTH, *options.capture_width_px);
    if (options.capture_height_px) {
      capture_.set(cv::CAP_PROP_FRAME_HEIGHT, *options.capture_height_px);
    }
    if (options.fps) capture_.set(cv::CAP_PROP_FPS, *options.fps);
    fps_ = capture_.get(cv::CAP_PROP_FPS);
    if (!valid_fps(fps_)) fps_ = options.fps.value_or(0.0);
    // The first frame proves the device streams and gives the real frame size.
    if (!grab(first_)) {
      throw SourceError(text_ + ": " + device + " opened but delivered no frame");
    }
    size_ = first_.image.size();
    has_first_ = true;
  }

  std::optional<VideoFrame> read() override {
    VideoFrame frame;
    if (has_first_) {
      frame = std::move(first_);
      has_first_ = false;
    } else if (!grab(frame)) {
      throw SourceError(text_ +
                        ": the camera stopped delivering frames (unplugged or taken by "
                        "another program?)");
    }
    if (frame.image.size() != size_) {
      throw SourceError(text_ + ": frame " + std::to_string(frame.index) + " is " +
                        size_text(frame.image.cols, frame.image.rows) + ", the first was " +
                        size_text(size_.width, size_.height));
    }
    return frame;
  }

  double fps() const override { return fps_; }
  cv::Size size() const override { return size_; }
  std::string describe() const override {
    return text_ + " (" + size_text(size_.width, size_.height) + ", " + std::to_string(fps_) +
           " fps, " + capture_.getBackendName() + ")";
  }

 private:
  bool grab(VideoFrame& frame) {
    cv::Mat image;
    try {
      if (!capture_.read(image) || image.empty()) return false;
    } catch (const cv::Exception&) {
      return false;
    }
    frame.capture_time_ns = clock_->now_ns();
    frame.index = next_index_++;
    frame.image = std::move(image);
    return true;
  }

  std::string text_;
  clock::Clock* clock_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  cv::Size size_;
  VideoFrame first_;
  bool has_first_ = false;
  std::uint64_t next_index_ = 0;
};

}  // namespace

std::unique_ptr<VideoSource> open_opencv_camera_source(const InputUri& uri,
                                                       const VideoSourceOptions& options,
                                                       clock::Clock& clock) {
  return std::make_unique<OpencvCameraSource>(uri, options, clock);
}

}  // namespace sigtrack::sources::details

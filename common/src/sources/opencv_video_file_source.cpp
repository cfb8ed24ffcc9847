// file: video through cv::VideoCapture (FFmpeg, or OpenCV's own MJPEG reader).

#include <cmath>
#include <filesystem>
#include <opencv2/videoio.hpp>
#include <string>
#include <system_error>

#include "details/video_backends.hpp"
#include "details/pacer.hpp"
#include "sigtrack/sources/recording_time.hpp"

namespace sigtrack::sources::details {
namespace {

class OpencvVideoFileSource final : public VideoSource {
 public:
  OpencvVideoFileSource(const InputUri& uri, const VideoSourceOptions& options, clock::Clock& clock)
      : text_(uri.text),
        use_container_timestamps_(options.use_container_timestamps),
        pacer_(options.pace, clock) {
    const std::filesystem::path path(uri.target);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw SourceError(text_ + ": no such video file");
    }
    // FFmpeg decodes every container a recording comes in; OpenCV's own MJPEG reader is the
    // fallback. Not CAP_ANY: on a file FFmpeg refuses it would probe GStreamer plugins (slow,
    // noisy, and leaking in libusb) and the image-sequence reader (images: does that).
    const bool opened = capture_.open(path.string(), cv::CAP_FFMPEG) ||
                        capture_.open(path.string(), cv::CAP_OPENCV_MJPEG);
    if (!opened || !capture_.isOpened()) {
      throw SourceError(text_ + ": OpenCV cannot open it as a video (FFmpeg, MJPEG)");
    }
    fps_ = options.fps.value_or(capture_.get(cv::CAP_PROP_FPS));
    if (!valid_fps(fps_)) {
      throw SourceError(text_ + ": the file gives no frame rate; set VideoSourceOptions::fps");
    }
    times_ = recording_times(path, options.start_time_ns);
    // Decode the first frame now: proves the file decodes and gives the real frame size.
    if (!grab_next() || pending_.empty()) {
      throw SourceError(text_ + ": no frame could be decoded (" + capture_.getBackendName() + ")");
    }
    size_ = pending_.size();
    has_pending_ = true;
  }

  std::optional<VideoFrame> read() override {
    if (!has_pending_ && (!grab_next() || pending_.empty())) return std::nullopt;
    has_pending_ = false;
    if (pending_.size() != size_) {
      throw SourceError(text_ + ": frame " + std::to_string(next_index_) + " is " +
                        size_text(pending_.cols, pending_.rows) + ", the first was " +
                        size_text(size_.width, size_.height));
    }
    VideoFrame frame;
    frame.index = next_index_++;
    frame.capture_time_ns = times_.start_time_ns + offset_ns(frame.index);
    frame.image = pending_;
    pending_ = cv::Mat();  // the next decode must not overwrite the frame handed out
    pacer_.wait_until(frame.capture_time_ns);
    return frame;
  }

  double fps() const override { return fps_; }
  cv::Size size() const override { return size_; }

  std::string describe() const override {
    return text_ + " (" + size_text(size_.width, size_.height) + ", " + std::to_string(fps_) +
           " fps, " + capture_.getBackendName() + ")";
  }

 private:
  bool grab_next() {
    if (!capture_.read(pending_)) return false;
    pending_pos_msec_ = capture_.get(cv::CAP_PROP_POS_MSEC);
    return true;
  }

  clock::Nanos offset_ns(std::uint64_t index) const {
    if (!times_.frame_times_ns.empty()) {
      if (index >= times_.frame_times_ns.size()) {
        throw SourceError(text_ + ": its sidecar lists " +
                          std::to_string(times_.frame_times_ns.size()) +
                          " frame times but the video has more frames");
      }
      return times_.frame_times_ns[index];
    }
    if (use_container_timestamps_) return std::llround(pending_pos_msec_ * 1e6);
    return frame_offset_from_fps_ns(index, fps_);
  }

  std::string text_;
  bool use_container_timestamps_;
  Pacer pacer_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  cv::Size size_;
  RecordingTimes times_;
  cv::Mat pending_;
  double pending_pos_msec_ = 0.0;
  bool has_pending_ = false;
  std::uint64_t next_index_ = 0;
};

}  // namespace

std::unique_ptr<VideoSource> open_opencv_video_file_source(const InputUri& uri,
                                                           const VideoSourceOptions& options,
                                                           clock::Clock& clock) {
  return std::make_unique<OpencvVideoFileSource>(uri, options, clock);
}

}  // namespace sigtrack::sources::details

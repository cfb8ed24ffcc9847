// The video and stereo recording and start-hold decorators of video_recorder.hpp.

#include "sigtrack/sources/video_recorder.hpp"

#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <utility>

#include "details/recording_support.hpp"
#include "details/video_backends.hpp"

namespace sigtrack::sources {
namespace {

namespace fs = std::filesystem;
using details::free_path;
using details::SidecarWriter;
using details::StartHold;

// The container's nominal rate when a source gives none (the sidecar holds the real times).
constexpr double kFallbackContainerFps = 30.0;

// One video file and its sidecar, opened at the first frame (its size and type decide).
class VideoTrack {
 public:
  VideoTrack(fs::path path, const RecorderOptions& options, double fps)
      : path_(std::move(path)),
        sidecar_(path_),
        fourcc_(options.video_fourcc),
        fps_(details::valid_fps(fps) ? fps : kFallbackContainerFps) {
    if (fourcc_.size() != 4) {
      throw SourceError("recording: video codec '" + fourcc_ + "' is not a four-character code");
    }
  }

  const fs::path& path() const { return path_; }
  const fs::path& sidecar() const { return sidecar_.path(); }

  void write(const cv::Mat& image, clock::Nanos capture_time_ns) {
    if (!writer_.isOpened()) open(image);
    if (image.size() != size_ || image.type() != type_) {
      throw SourceError("recording: " + path_.string() + ": a frame of another size or type");
    }
    if (image.depth() == CV_8U) {
      writer_.write(image);
    } else {  // the writers take 8-bit images only
      cv::Mat eight;
      image.convertTo(eight, CV_8U);
      writer_.write(eight);
    }
    sidecar_.frame(capture_time_ns);
  }

  // The sidecar's start: the first frame's capture time.
  void start(clock::Nanos start_time_ns) { sidecar_.start(start_time_ns, true); }
  bool started() const { return sidecar_.started(); }

 private:
  void open(const cv::Mat& first) {
    size_ = first.size();
    type_ = first.type();
    const int fourcc = cv::VideoWriter::fourcc(fourcc_[0], fourcc_[1], fourcc_[2], fourcc_[3]);
    const bool color = first.channels() != 1;
    writer_.open(path_.string(), cv::CAP_FFMPEG, fourcc, fps_, size_,
                 {cv::VIDEOWRITER_PROP_IS_COLOR, color ? 1 : 0});
    if (!writer_.isOpened()) {
      throw SourceError("recording: OpenCV (FFmpeg) cannot write " + path_.string() + " with " +
                        fourcc_ + " (RecorderOptions::video_fourcc, e.g. MJPG with .avi)");
    }
  }

  fs::path path_;
  SidecarWriter sidecar_;
  std::string fourcc_;
  double fps_;
  cv::VideoWriter writer_;
  cv::Size size_;
  int type_ = 0;
};

class RecordingVideoSource final : public VideoSource {
 public:
  RecordingVideoSource(std::unique_ptr<VideoSource> inner, const RecorderOptions& options,
                       RecorderFiles* files)
      : inner_(std::move(inner)),
        track_(free_path(options.dir, options.name, options.video_extension), options,
               inner_->fps()) {
    if (files) *files = {track_.path(), track_.sidecar(), {}};
  }

  std::optional<VideoFrame> read() override {
    auto frame = inner_->read();
    if (!frame) return frame;
    if (!track_.started()) track_.start(frame->capture_time_ns);
    track_.write(frame->image, frame->capture_time_ns);
    return frame;
  }

  double fps() const override { return inner_->fps(); }
  cv::Size size() const override { return inner_->size(); }
  std::string describe() const override {
    return inner_->describe() + ", recorded to " + track_.path().string();
  }

 private:
  std::unique_ptr<VideoSource> inner_;
  VideoTrack track_;
};

class RecordingStereoSource final : public StereoSource {
 public:
  RecordingStereoSource(std::unique_ptr<StereoSource> inner, const RecorderOptions& options,
                        RecorderFiles* files)
      : inner_(std::move(inner)),
        left_(free_path(options.dir, options.name + "-left", options.video_extension), options,
              inner_->fps()),
        right_(right_path(left_.path()), options, inner_->fps()) {
    if (files) *files = {left_.path(), left_.sidecar(), right_.path()};
  }

  std::optional<StereoFramePair> read() override {
    auto pair = inner_->read();
    if (!pair) return pair;
    if (!left_.started()) {
      left_.start(pair->capture_time_ns);
      right_.start(pair->capture_time_ns);
    }
    // Both sides carry the pair's (left camera's) time: pair: matches them by index.
    left_.write(pair->left, pair->capture_time_ns);
    right_.write(pair->right, pair->capture_time_ns);
    return pair;
  }

  double fps() const override { return inner_->fps(); }
  cv::Size size() const override { return inner_->size(); }
  std::string describe() const override {
    return inner_->describe() + ", recorded to " + left_.path().string() + " + " +
           right_.path().filename().string();
  }

 private:
  // "stereo-left-1.mkv" -> "stereo-right-1.mkv": the two sides keep the same suffix.
  static fs::path right_path(const fs::path& left) {
    auto name = left.filename().string();
    name.replace(name.rfind("-left"), 5, "-right");
    return left.parent_path() / name;
  }

  std::unique_ptr<StereoSource> inner_;
  VideoTrack left_;
  VideoTrack right_;
};

// A camera or a stereo pair held until its start (both give frames at a rate and a size).
template <class Source>
class HeldFrameSource final : public Source {
 public:
  HeldFrameSource(std::unique_ptr<Source> inner, StartHold hold)
      : inner_(std::move(inner)), hold_(hold) {}
  auto read() -> decltype(std::declval<Source&>().read()) override {
    if (!hold_.before_read()) return std::nullopt;
    return inner_->read();
  }
  double fps() const override { return inner_->fps(); }
  cv::Size size() const override { return inner_->size(); }
  std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<Source> inner_;
  StartHold hold_;
};

}  // namespace

std::unique_ptr<VideoSource> record_video_source(std::unique_ptr<VideoSource> inner,
                                                 const RecorderOptions& options,
                                                 RecorderFiles* files) {
  return std::make_unique<RecordingVideoSource>(std::move(inner), options, files);
}

std::unique_ptr<StereoSource> record_stereo_source(std::unique_ptr<StereoSource> inner,
                                                   const RecorderOptions& options,
                                                   RecorderFiles* files) {
  return std::make_unique<RecordingStereoSource>(std::move(inner), options, files);
}

std::unique_ptr<VideoSource> wrap_node_source(std::unique_ptr<VideoSource> source,
                                              const InputUri& uri,
                                              const VideoSourceOptions& options,
                                              clock::Clock& clock, const fs::path& record_dir,
                                              const std::string& name) {
  return details::wrap<HeldFrameSource<VideoSource>>(std::move(source), uri, options, clock,
                                                     record_dir, name, &record_video_source);
}

std::unique_ptr<StereoSource> wrap_node_source(std::unique_ptr<StereoSource> source,
                                               const InputUri& uri,
                                               const StereoSourceOptions& options,
                                               clock::Clock& clock, const fs::path& record_dir,
                                               const std::string& name) {
  return details::wrap<HeldFrameSource<StereoSource>>(std::move(source), uri, options, clock,
                                                      record_dir, name, &record_stereo_source);
}

}  // namespace sigtrack::sources

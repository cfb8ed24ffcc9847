// The recording and start-hold decorators of recorder.hpp.

#include "sigtrack/sources/recorder.hpp"

#include <sndfile.h>

#include <fstream>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "details/backends.hpp"
#include "sigtrack/sources/recording_time.hpp"

namespace sigtrack::sources {
namespace {

namespace fs = std::filesystem;

// The container's nominal rate when a source gives none (the sidecar holds the real times).
constexpr double kFallbackContainerFps = 30.0;

// "<dir>/<name><suffix>", or "<dir>/<name>-N<suffix>" when taken (a reopened camera).
fs::path free_path(const fs::path& dir, const std::string& name, const std::string& suffix) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw SourceError("recording: cannot create " + dir.string() + ": " + ec.message());
  fs::path p = dir / (name + suffix);
  for (int n = 1; fs::exists(p, ec); ++n) p = dir / (name + "-" + std::to_string(n) + suffix);
  return p;
}

// The .time.yaml of recording_time.hpp, written as it goes: block style, so that the file is
// valid YAML after every flushed line.
class SidecarWriter {
 public:
  explicit SidecarWriter(fs::path media) : path_(sidecar_path(media)) {}

  const fs::path& path() const { return path_; }

  void start(clock::Nanos start_time_ns, bool with_frame_times) {
    out_.open(path_, std::ios::trunc);
    if (!out_) throw SourceError("recording: cannot write " + path_.string());
    out_ << "# written by the recorder (recorder.hpp): capture times on the node's clock\n";
    out_ << "start_time_ns: " << start_time_ns << "\n";
    if (with_frame_times) out_ << "frame_times_ns:\n";
    out_.flush();
    start_ns_ = start_time_ns;
  }

  void frame(clock::Nanos capture_time_ns) {
    out_ << "  - " << (capture_time_ns - start_ns_) << "\n";
    out_.flush();
    if (!out_) throw SourceError("recording: write failed on " + path_.string());
  }

  bool started() const { return out_.is_open(); }

 private:
  fs::path path_;
  std::ofstream out_;
  clock::Nanos start_ns_ = 0;
};

// ---------------------------------------------------------------- audio

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};

class RecordingAudioSource final : public AudioSource {
 public:
  RecordingAudioSource(std::unique_ptr<AudioSource> inner, const RecorderOptions& options,
                       RecorderFiles* files)
      : inner_(std::move(inner)),
        path_(free_path(options.dir, options.name, ".wav")),
        sidecar_(path_) {
    const auto f = inner_->format();
    SF_INFO info{};
    info.samplerate = f.sample_rate_hz;
    info.channels = f.channels;
    // Float: the samples as read, bit for bit (a float input may exceed [-1, 1]). A WAV holds
    // 4 GB: 5.8 h of 2 channels at 48 kHz, 2.9 h of 4.
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    file_.reset(sf_open(path_.c_str(), SFM_WRITE, &info));
    if (!file_) {
      throw SourceError("recording: libsndfile cannot create " + path_.string() + ": " +
                        sf_strerror(nullptr));
    }
    if (files) *files = {path_, sidecar_.path(), {}};
  }

  AudioFormat format() const override { return inner_->format(); }

  std::optional<AudioBlock> read(std::size_t frames) override {
    auto block = inner_->read(frames);
    if (!block) {
      sf_write_sync(file_.get());
      return block;
    }
    if (!sidecar_.started()) {
      sidecar_.start(block->capture_time_ns, false);
      first_index_ = block->first_frame_index;
      written_ = 0;
    }
    const std::uint64_t at = block->first_frame_index - first_index_;
    if (at > written_) {  // frames the device lost: silence keeps index / rate the capture time
      std::vector<float> zeros(static_cast<std::size_t>(at - written_) *
                               static_cast<std::size_t>(block->format.channels));
      write(zeros.data(), static_cast<sf_count_t>(at - written_));
    }
    write(block->samples.data(), static_cast<sf_count_t>(block->frames()));
    return block;
  }

  std::string describe() const override {
    return inner_->describe() + ", recorded to " + path_.string();
  }

 private:
  void write(const float* samples, sf_count_t frames) {
    if (frames <= 0) return;
    if (sf_writef_float(file_.get(), samples, frames) != frames) {
      throw SourceError("recording: write failed on " + path_.string() + ": " +
                        sf_strerror(file_.get()));
    }
    written_ += static_cast<std::uint64_t>(frames);
  }

  std::unique_ptr<AudioSource> inner_;
  fs::path path_;
  SidecarWriter sidecar_;
  std::unique_ptr<SNDFILE, SndfileCloser> file_;
  std::uint64_t first_index_ = 0;
  std::uint64_t written_ = 0;
};

// ---------------------------------------------------------------- video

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

// ---------------------------------------------------------------- the start hold

// Sleeps until `start_ns` on the clock, once, before the first read.
class StartHold {
 public:
  StartHold(clock::Clock& clock, clock::Nanos start_ns) : clock_(&clock), start_ns_(start_ns) {
    const auto ahead = start_ns - clock.now_ns();
    if (ahead > kMaxStartHoldNs) {
      throw SourceError("--start-time-ns " + std::to_string(start_ns) + " is " +
                        std::to_string(ahead / clock::kNanosPerSecond) +
                        " s ahead of the node's clock; it is on the monotonic clock (DESIGN.md, "
                        "\"Time\"), not the wall clock");
    }
  }
  void before_read() {
    if (done_) return;
    done_ = true;
    clock_->sleep_until_ns(start_ns_);
  }

 private:
  clock::Clock* clock_;
  clock::Nanos start_ns_;
  bool done_ = false;
};

class HeldAudioSource final : public AudioSource {
 public:
  HeldAudioSource(std::unique_ptr<AudioSource> inner, StartHold hold)
      : inner_(std::move(inner)), hold_(hold) {}
  AudioFormat format() const override { return inner_->format(); }
  std::optional<AudioBlock> read(std::size_t frames) override {
    hold_.before_read();
    return inner_->read(frames);
  }
  std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<AudioSource> inner_;
  StartHold hold_;
};

class HeldVideoSource final : public VideoSource {
 public:
  HeldVideoSource(std::unique_ptr<VideoSource> inner, StartHold hold)
      : inner_(std::move(inner)), hold_(hold) {}
  std::optional<VideoFrame> read() override {
    hold_.before_read();
    return inner_->read();
  }
  double fps() const override { return inner_->fps(); }
  cv::Size size() const override { return inner_->size(); }
  std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<VideoSource> inner_;
  StartHold hold_;
};

class HeldStereoSource final : public StereoSource {
 public:
  HeldStereoSource(std::unique_ptr<StereoSource> inner, StartHold hold)
      : inner_(std::move(inner)), hold_(hold) {}
  std::optional<StereoFramePair> read() override {
    hold_.before_read();
    return inner_->read();
  }
  double fps() const override { return inner_->fps(); }
  cv::Size size() const override { return inner_->size(); }
  std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<StereoSource> inner_;
  StartHold hold_;
};

template <class Held, class Source, class Options, class Record>
std::unique_ptr<Source> wrap(std::unique_ptr<Source> source, const InputUri& uri,
                             const Options& options, clock::Clock& clock,
                             const fs::path& record_dir, const std::string& name, Record record) {
  // The hold sits inside the recorder: the recording starts with the first sample read.
  if (holds_until_start(uri, options.pace, options.start_time_ns)) {
    source = std::make_unique<Held>(std::move(source), StartHold(clock, *options.start_time_ns));
  }
  if (!record_dir.empty()) {
    RecorderOptions ro;
    ro.dir = record_dir;
    ro.name = name;
    source = record(std::move(source), ro, nullptr);
  }
  return source;
}

}  // namespace

std::unique_ptr<AudioSource> record_audio_source(std::unique_ptr<AudioSource> inner,
                                                 const RecorderOptions& options,
                                                 RecorderFiles* files) {
  return std::make_unique<RecordingAudioSource>(std::move(inner), options, files);
}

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

bool holds_until_start(const InputUri& uri, Pace pace, const std::optional<clock::Nanos>& start) {
  using S = InputUri::Scheme;
  const bool recording = uri.scheme == S::kFile || uri.scheme == S::kImages ||
                         uri.scheme == S::kPair || uri.scheme == S::kSideBySide;
  return recording && pace == Pace::kRealtime && start.has_value();
}

std::unique_ptr<AudioSource> wrap_node_source(std::unique_ptr<AudioSource> source,
                                              const InputUri& uri,
                                              const AudioSourceOptions& options,
                                              clock::Clock& clock, const fs::path& record_dir,
                                              const std::string& name) {
  return wrap<HeldAudioSource>(std::move(source), uri, options, clock, record_dir, name,
                               &record_audio_source);
}

std::unique_ptr<VideoSource> wrap_node_source(std::unique_ptr<VideoSource> source,
                                              const InputUri& uri,
                                              const VideoSourceOptions& options,
                                              clock::Clock& clock, const fs::path& record_dir,
                                              const std::string& name) {
  return wrap<HeldVideoSource>(std::move(source), uri, options, clock, record_dir, name,
                               &record_video_source);
}

std::unique_ptr<StereoSource> wrap_node_source(std::unique_ptr<StereoSource> source,
                                               const InputUri& uri,
                                               const StereoSourceOptions& options,
                                               clock::Clock& clock, const fs::path& record_dir,
                                               const std::string& name) {
  return wrap<HeldStereoSource>(std::move(source), uri, options, clock, record_dir, name,
                                &record_stereo_source);
}

}  // namespace sigtrack::sources

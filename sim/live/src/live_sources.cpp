#include "sigtrack/sim/live_sources.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/scene_audio.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
using clock::Nanos;
using sources::InputUri;
using sources::Pace;
using sources::SourceError;

// A scene for a sim: input; every failure a SourceError that names the file.
Scene load_live_scene(const InputUri& uri) {
  if (uri.scheme != InputUri::Scheme::kSim) {
    throw SourceError(uri.text + " is not a sim: input (sim:SCENE.yaml)");
  }
  const fs::path path = uri.target;
  if (path.empty()) throw SourceError(uri.text + ": no scene file given (sim:SCENE.yaml)");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw SourceError("sim: scene file " + path.string() + " does not exist or is not a file");
  }
  try {
    return load_scene(path);
  } catch (const std::exception& e) {
    // A ConfigError's message already starts with file:line: key.
    throw SourceError("sim: cannot load scene " + path.string() + ": " + e.what());
  }
}

// Scene time on the injected clock (see live_sources.hpp).
class SceneClock {
 public:
  SceneClock(clock::Clock& clock, std::optional<Nanos> start_ns, Pace pace)
      : clock_(&clock), requested_start_ns_(start_ns), pace_(pace) {}

  // Fixes the start at the first call; returns how far the present is past the start (0 in fast
  // mode and before the start): where a realtime source joins the scene.
  Nanos begin() {
    if (!started_) {
      start_ns_ = requested_start_ns_.value_or(clock_->now_ns());
      started_ = true;
    }
    if (pace_ == Pace::kFast) return 0;
    return std::max<Nanos>(0, clock_->now_ns() - start_ns_);
  }
  Nanos start_ns() const { return start_ns_; }
  Nanos capture_ns(double scene_time_s) const {
    return start_ns_ + static_cast<Nanos>(std::llround(scene_time_s * clock::kNanosPerSecond));
  }
  void wait_until(Nanos capture_ns) {
    if (pace_ == Pace::kRealtime) clock_->sleep_until_ns(capture_ns);
  }
  Pace pace() const { return pace_; }

 private:
  clock::Clock* clock_;
  std::optional<Nanos> requested_start_ns_;
  Pace pace_;
  bool started_ = false;
  Nanos start_ns_ = 0;
};

// Closed loop once the motor has spoken, the scene's key-frames before.
BodyMotion body_motion(const Scene& scene, const BodyYawFeed* feed, Nanos capture_ns,
                       double scene_time_s) {
  if (feed != nullptr) {
    if (const auto m = feed->motion_at(capture_ns)) return *m;
  }
  return {body_yaw_at(scene, scene_time_s), body_yaw_rate_at(scene, scene_time_s)};
}

std::string loop_name(const BodyYawFeed* feed) {
  return feed != nullptr ? "body yaw from motor state" : "open loop";
}

class LiveAudioSource final : public sources::AudioSource {
 public:
  LiveAudioSource(const InputUri& uri, const sources::AudioSourceOptions& options,
                  clock::Clock& clock, std::shared_ptr<const BodyYawFeed> feed,
                  const LiveSourceOptions& live)
      : text_(uri.text),
        scene_(load_live_scene(uri)),
        feed_(std::move(feed)),
        clock_(clock, options.start_time_ns, options.pace) {
    format_.sample_rate_hz = options.expect_sample_rate_hz.value_or(live.default_sample_rate_hz);
    format_.channels = options.expect_channels.value_or(live.default_channels);
    if (format_.channels != 2 && format_.channels != 4) {
      throw SourceError(text_ + ": the simulator renders 2 channels (ears) or 4 (ears and inner " +
                        "body mics), not " + std::to_string(format_.channels));
    }
    if (format_.sample_rate_hz <= 0) {
      throw SourceError(text_ + ": sample rate must be > 0, not " +
                        std::to_string(format_.sample_rate_hz));
    }
    try {
      hrirs_ = make_hrir_set(scene_, format_.sample_rate_hz);
      stream_ = std::make_unique<SceneAudioStream>(
          scene_, *hrirs_,
          [this](double t_s) {
            return body_motion(scene_, feed_.get(), clock_.capture_ns(t_s), t_s);
          },
          format_.sample_rate_hz);
    } catch (const std::exception& e) {
      throw SourceError(text_ + " (" + scene_.source.string() + "): " + e.what());
    }
  }

  sources::AudioFormat format() const override { return format_; }

  std::optional<sources::AudioBlock> read(std::size_t frames) override {
    if (frames == 0) throw std::invalid_argument(text_ + ": read(0 frames)");
    if (!started_) {
      started_ = true;
      const Nanos late_ns = clock_.begin();
      if (late_ns > 0) stream_->seek(frames_in(late_ns));
    }
    const std::size_t next = stream_->next_sample();
    const std::size_t total = stream_->total_samples();
    if (next >= total) return std::nullopt;
    const std::size_t n = std::min(frames, total - next);
    const int fs = format_.sample_rate_hz;
    // The block is captured once its last frame has been: then render with the yaw of now.
    clock_.wait_until(clock_.start_ns() + sources::frame_offset_ns(next + n, fs));
    sources::AudioBlock block;
    block.capture_time_ns = clock_.start_ns() + sources::frame_offset_ns(next, fs);
    block.first_frame_index = next;
    block.format = format_;
    block.samples.reserve(n * static_cast<std::size_t>(format_.channels));
    stream_->render_interleaved(n, format_.channels, block.samples);
    return block;
  }

  std::string describe() const override {
    std::ostringstream s;
    s << text_ << " (" << format_.sample_rate_hz << " Hz, " << format_.channels << " ch, "
      << scene_.duration_s << " s scene, " << sources::pace_name(clock_.pace()) << ", "
      << loop_name(feed_.get()) << ")";
    return s.str();
  }

 private:
  // Frames of the scene that have passed `ns` after its start (floor, no overflow).
  std::size_t frames_in(Nanos ns) const {
    const auto fs = static_cast<Nanos>(format_.sample_rate_hz);
    const Nanos whole_s = ns / clock::kNanosPerSecond;
    const Nanos rest = ns % clock::kNanosPerSecond;
    return static_cast<std::size_t>(whole_s * fs + rest * fs / clock::kNanosPerSecond);
  }

  std::string text_;
  Scene scene_;
  std::shared_ptr<const BodyYawFeed> feed_;
  SceneClock clock_;
  sources::AudioFormat format_;
  std::unique_ptr<HrirSet> hrirs_;
  std::unique_ptr<SceneAudioStream> stream_;
  bool started_ = false;
};

// Frame k of a camera is at scene time k / fps, for k / fps < duration (frame_times_s).
class FrameClock {
 public:
  FrameClock(const Scene& scene, double fps, const std::optional<Nanos>& start, Pace pace,
             clock::Clock& clock)
      : duration_s_(scene.duration_s), fps_(fps), clock_(clock, start, pace) {}

  struct Due {
    double scene_time_s;
    Nanos capture_ns;
    std::uint64_t index;  // 0 for the stream's first frame
  };
  // Waits (realtime) for the next frame's time; nothing after the scene's end.
  std::optional<Due> next() {
    if (!started_) {
      started_ = true;
      const Nanos late_ns = clock_.begin();
      // A late source starts with the first frame not yet past.
      if (late_ns > 0) {
        const double late_frames = static_cast<double>(late_ns) / clock::kNanosPerSecond * fps_;
        scene_frame_ = static_cast<std::uint64_t>(std::ceil(late_frames - 1e-9));
      }
    }
    const double t_s = static_cast<double>(scene_frame_) / fps_;
    if (t_s >= duration_s_) return std::nullopt;
    const Nanos capture_ns = clock_.capture_ns(t_s);
    clock_.wait_until(capture_ns);
    ++scene_frame_;
    return Due{t_s, capture_ns, delivered_++};
  }
  Pace pace() const { return clock_.pace(); }

 private:
  double duration_s_;
  double fps_;
  SceneClock clock_;
  bool started_ = false;
  std::uint64_t scene_frame_ = 0;
  std::uint64_t delivered_ = 0;
};

double frame_rate(const InputUri& uri, const Scene& scene, const sources::VideoSourceOptions& o) {
  const double fps = o.fps.value_or(scene.robot.camera.fps);
  if (!(fps > 0.0)) throw SourceError(uri.text + ": frame rate must be > 0");
  return fps;
}

FaceImages load_faces(const InputUri& uri, const Scene& scene) {
  try {
    return FaceImages::load(scene);
  } catch (const std::exception& e) {
    throw SourceError(uri.text + " (" + scene.source.string() + "): " + e.what());
  }
}

class LiveVideoSource final : public sources::VideoSource {
 public:
  LiveVideoSource(const InputUri& uri, const sources::VideoSourceOptions& options,
                  clock::Clock& clock, std::shared_ptr<const BodyYawFeed> feed,
                  const LiveSourceOptions& live)
      : text_(uri.text),
        scene_(load_live_scene(uri)),
        feed_(std::move(feed)),
        fps_(frame_rate(uri, scene_, options)),
        frames_(scene_, fps_, options.start_time_ns, options.pace, clock),
        renderer_(scene_, load_faces(uri, scene_), live.video) {}

  std::optional<sources::VideoFrame> read() override {
    const auto due = frames_.next();
    if (!due) return std::nullopt;
    sources::VideoFrame frame;
    frame.capture_time_ns = due->capture_ns;
    frame.index = due->index;
    const BodyMotion m = body_motion(scene_, feed_.get(), due->capture_ns, due->scene_time_s);
    frame.image = renderer_.camera_frame(due->scene_time_s, m.yaw_deg);
    return frame;
  }
  double fps() const override { return fps_; }
  cv::Size size() const override {
    return {scene_.robot.camera.width_px, scene_.robot.camera.height_px};
  }
  std::string describe() const override {
    std::ostringstream s;
    s << text_ << " (camera " << size().width << "x" << size().height << " at " << fps_ << " fps, "
      << scene_.duration_s << " s scene, " << sources::pace_name(frames_.pace()) << ", "
      << loop_name(feed_.get()) << ")";
    return s.str();
  }

 private:
  std::string text_;
  Scene scene_;
  std::shared_ptr<const BodyYawFeed> feed_;
  double fps_;
  FrameClock frames_;
  VideoRenderer renderer_;
};

class LiveStereoSource final : public sources::StereoSource {
 public:
  LiveStereoSource(const InputUri& uri, const sources::StereoSourceOptions& options,
                   clock::Clock& clock, std::shared_ptr<const BodyYawFeed> feed,
                   const LiveSourceOptions& live)
      : text_(uri.text),
        scene_(load_live_scene(uri)),
        feed_(std::move(feed)),
        fps_(frame_rate(uri, scene_, options)),
        frames_(scene_, fps_, options.start_time_ns, options.pace, clock),
        renderer_(scene_, load_faces(uri, scene_), live.video) {}

  std::optional<sources::StereoFramePair> read() override {
    const auto due = frames_.next();
    if (!due) return std::nullopt;
    const BodyMotion m = body_motion(scene_, feed_.get(), due->capture_ns, due->scene_time_s);
    StereoFrame f = renderer_.stereo_frame(due->scene_time_s, m.yaw_deg);
    sources::StereoFramePair pair;
    pair.capture_time_ns = due->capture_ns;
    pair.index = due->index;
    pair.left = std::move(f.left);
    pair.right = std::move(f.right);
    return pair;
  }
  double fps() const override { return fps_; }
  cv::Size size() const override {
    return {scene_.robot.camera.width_px, scene_.robot.camera.height_px};
  }
  std::string describe() const override {
    std::ostringstream s;
    s << text_ << " (stereo pair " << size().width << "x" << size().height << ", baseline "
      << scene_.robot.stereo_baseline_m << " m, at " << fps_ << " fps, " << scene_.duration_s
      << " s scene, " << sources::pace_name(frames_.pace()) << ", " << loop_name(feed_.get())
      << ")";
    return s.str();
  }

 private:
  std::string text_;
  Scene scene_;
  std::shared_ptr<const BodyYawFeed> feed_;
  double fps_;
  FrameClock frames_;
  VideoRenderer renderer_;
};

}  // namespace

std::unique_ptr<sources::AudioSource> open_live_audio_source(
    const InputUri& uri, const sources::AudioSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live) {
  return std::make_unique<LiveAudioSource>(uri, options, clock, std::move(feed), live);
}

std::unique_ptr<sources::VideoSource> open_live_video_source(
    const InputUri& uri, const sources::VideoSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live) {
  return std::make_unique<LiveVideoSource>(uri, options, clock, std::move(feed), live);
}

std::unique_ptr<sources::StereoSource> open_live_stereo_source(
    const InputUri& uri, const sources::StereoSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live) {
  return std::make_unique<LiveStereoSource>(uri, options, clock, std::move(feed), live);
}

void register_live_sources(std::shared_ptr<const BodyYawFeed> feed, LiveSourceOptions live) {
  sources::register_audio_backend(
      InputUri::Scheme::kSim,
      [feed, live](const InputUri& uri, const sources::AudioSourceOptions& options,
                   clock::Clock& clock) {
        return open_live_audio_source(uri, options, clock, feed, live);
      });
  sources::register_video_backend(
      InputUri::Scheme::kSim,
      [feed, live](const InputUri& uri, const sources::VideoSourceOptions& options,
                   clock::Clock& clock) {
        return open_live_video_source(uri, options, clock, feed, live);
      });
  sources::register_stereo_backend(
      InputUri::Scheme::kSim,
      [feed, live](const InputUri& uri, const sources::StereoSourceOptions& options,
                   clock::Clock& clock) {
        return open_live_stereo_source(uri, options, clock, feed, live);
      });
}

void unregister_live_sources() {
  sources::register_audio_backend(InputUri::Scheme::kSim, {});
  sources::register_video_backend(InputUri::Scheme::kSim, {});
  sources::register_stereo_backend(InputUri::Scheme::kSim, {});
}

}  // namespace sigtrack::sim

#include "sigtrack/sim/live_sources.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "live_scene.hpp"
#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim {
namespace {

// live_scene.hpp: the scene, its clock, the body's motion, and the names they use.
using namespace details;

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
  register_live_audio_source(feed, live);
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
  unregister_live_audio_source();
  sources::register_video_backend(InputUri::Scheme::kSim, {});
  sources::register_stereo_backend(InputUri::Scheme::kSim, {});
}

}  // namespace sigtrack::sim

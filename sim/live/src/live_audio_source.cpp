#include "sigtrack/sim/live_audio_source.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "live_scene.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/scene_audio.hpp"

namespace sigtrack::sim {
namespace {

// live_scene.hpp: the scene, its clock, the body's motion, and the names they use.
using namespace details;

class LiveAudioSource final : public sources::AudioSource {
 public:
  LiveAudioSource(const InputUri& uri, const sources::AudioSourceOptions& options,
                  clock::Clock& clock, std::shared_ptr<const BodyYawFeed> feed,
                  const LiveAudioOptions& live)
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

}  // namespace

std::unique_ptr<sources::AudioSource> open_live_audio_source(
    const InputUri& uri, const sources::AudioSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveAudioOptions& live) {
  return std::make_unique<LiveAudioSource>(uri, options, clock, std::move(feed), live);
}

void register_live_audio_source(std::shared_ptr<const BodyYawFeed> feed, LiveAudioOptions live) {
  sources::register_audio_backend(
      InputUri::Scheme::kSim,
      [feed, live](const InputUri& uri, const sources::AudioSourceOptions& options,
                   clock::Clock& clock) {
        return open_live_audio_source(uri, options, clock, feed, live);
      });
}

void unregister_live_audio_source() { sources::register_audio_backend(InputUri::Scheme::kSim, {}); }

}  // namespace sigtrack::sim

#pragma once
// Renders a scene's microphone signals: every talker's voice, gated by its speaking intervals,
// through the head model of the scene (KEMAR HRIRs or a rigid sphere) from its direction relative
// to the turning body, in the scene's shoebox room, plus diffuse noise and motor noise.
//
// Two forms: SceneAudioStream renders block by block with the body's yaw asked for when each block
// is due (the live source: the yaw comes from the motor), and render_scene_audio renders the whole
// scene open loop (the body follows the scene's key-frames) as a loop over it.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"
#include "sigtrack/sim/motor_noise.hpp"
#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim {

// Full scale (a sample of 1.0) is 120 dB SPL: a room's noise_level_db of 40 is then an RMS of
// 1e-4. Ours: a loud talker at 1 m (~70 dB SPL) lands near -50 dBFS, like a real 16-bit capture
// with headroom.
inline constexpr double kFullScaleDbSpl = 120.0;
// A voice at 1 m is rendered at this RMS (about 65 dB SPL at 1 m, conversational speech).
inline constexpr double kVoiceRmsAt1m = 0.00178;

struct SceneAudio {
  int sample_rate_hz = 48000;
  StereoSignal ears;                           // left ear, right ear
  std::vector<float> inner_left, inner_right;  // the body's inner microphones
  // Interleaved frames in the scene's channel order: left, right[, inner left, inner right].
  std::vector<float> interleaved(int channels) const;
};

// The scene's head model (a KEMAR SOFA file or a rigid sphere of the scene's radius).
std::unique_ptr<HrirSet> make_hrir_set(const Scene& scene, int sample_rate_hz = 48000);

// The voice a person says during their speaking intervals: their recordings in order, loudness
// normalised, played only inside the intervals (a pause resumes where the voice stopped).
std::vector<float> speech_track(const Person& person, double duration_s, int sample_rate_hz);

// The body's yaw in the room (deg, counter-clockwise) and how fast it turns, at a scene time.
struct BodyMotion {
  double yaw_deg = 0.0;
  double yaw_rate_deg_s = 0.0;
};
using BodyMotionFn = std::function<BodyMotion(double t_s)>;

// Open loop: the scene's own body-yaw key-frames (body_yaw_at, body_yaw_rate_at). Holds `scene`
// by reference.
BodyMotionFn scene_body_motion(const Scene& scene);

// The scene's audio rendered block by block (RenderOptions::block_size samples, 1024 at 48 kHz):
// block n is rendered when it is asked for, with the body's motion from `body_motion_at` at the
// block's end (yaw: directions of the talkers and of their image sources) and at every millisecond
// inside it (yaw rate: motor noise), so a turn of the body turns what the ears hear from that block
// on. What does not depend on motion — the speech tracks, the late tails (diffuse: taken with the
// talkers' directions at t = 0 and the scene's own body yaw) and the background noise — is made for
// the whole scene in the constructor.
class SceneAudioStream {
 public:
  // Loads the voices (throws naming a file that does not load). `scene` is copied; `hrirs` must
  // outlive the stream. body_motion_at is called from the thread that calls render().
  SceneAudioStream(const Scene& scene, const HrirSet& hrirs, BodyMotionFn body_motion_at,
                   int sample_rate_hz = 48000);
  ~SceneAudioStream();
  SceneAudioStream(const SceneAudioStream&) = delete;
  SceneAudioStream& operator=(const SceneAudioStream&) = delete;

  int sample_rate_hz() const;
  // Samples in the scene: ceil(duration_s * rate).
  std::size_t total_samples() const;
  // The next sample render() gives.
  std::size_t next_sample() const;
  // Goes on from `sample` (a node joining a running scene): the talkers' filters start there as if
  // each talker had stood still until then, the motor noise starts afresh. Block boundaries follow
  // the new start, so samples differ from an unbroken rendering by float rounding and by where
  // the HRIRs were refreshed.
  void seek(std::size_t sample);

  // Renders the next min(frames, total_samples() - next_sample()) frames; returns how many (0 at
  // the scene's end). Channels: left ear, right ear, inner left, inner right; each span holds at
  // least `frames` samples, or is empty for a channel that is not wanted.
  std::size_t render(std::size_t frames, std::array<std::span<float>, 4> channels);
  // The same, appended to `interleaved` in the scene's channel order; channels is 2 or 4.
  std::size_t render_interleaved(std::size_t frames, int channels, std::vector<float>& interleaved);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole scene open loop (body yaw from the scene's key-frames): a SceneAudioStream read to the
// end.
SceneAudio render_scene_audio(const Scene& scene, const HrirSet& hrirs, int sample_rate_hz = 48000);

}  // namespace sigtrack::sim

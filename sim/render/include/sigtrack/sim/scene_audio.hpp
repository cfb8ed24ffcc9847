#pragma once
// Renders a scene's microphone signals: every talker's voice, gated by its speaking intervals,
// through the head model of the scene (KEMAR HRIRs or a rigid sphere) from its direction relative
// to the turning body, in the scene's shoebox room, plus diffuse noise and motor noise.

#include <cstdint>
#include <memory>
#include <vector>

#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"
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

SceneAudio render_scene_audio(const Scene& scene, const HrirSet& hrirs, int sample_rate_hz = 48000);

}  // namespace sigtrack::sim

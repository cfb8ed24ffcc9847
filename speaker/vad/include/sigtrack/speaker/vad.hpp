#pragma once
// Voice activity detection on 10 ms frames (issue 6, "Processing"): which frames hold speech, so
// that speaker models are trained and scored on speech only.
//
// Two detectors, chosen by VadConfig::method:
//   webrtc  WebRTC's detector (a per-band GMM of speech and noise with its own hangover), run
//           through the public AudioProcessing API of Debian's libwebrtc-audio-processing.
//           Rates: 8, 16, 32 or 48 kHz. It expects telephone levels: speech at -55 dBFS (a
//           talker at 1 m through a microphone at sane gain, and the simulator's scenes) gives
//           it nothing at all (measured), so it is not the default.
//   energy  our documented rule (the default), for any rate and level: a frame is speech when its
//   level is more than
//           energy_threshold_db above an adaptive noise floor (the floor follows a quieter frame
//           at once and rises by at most floor_rise_db_per_s otherwise, a minimum tracker after
//           Martin 2001 in its simplest form), and the next hangover_ms after a speech frame
//           count as speech too (word endings and short stops are quieter than vowels).
// Both: a frame below min_level_dbfs is never speech (digital silence, a far-away noise).
// Levels are 10 log10(mean square) with full scale 1.0 (a full-scale sine is -3 dBFS).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"

namespace sigtrack::speaker {

struct VadConfig {
  enum class Method { kWebRtc, kEnergy };
  // WebRTC's four settings, from "very low likelihood of speech" (its most aggressive mode,
  // which keeps noise out best) to "high" (clips least speech).
  enum class Likelihood { kVeryLow, kLow, kModerate, kHigh };

  Method method = Method::kEnergy;
  double min_level_dbfs = -85.0;
  Likelihood webrtc_likelihood = Likelihood::kVeryLow;
  double energy_threshold_db = 10.0;
  double floor_rise_db_per_s = 3.0;
  double hangover_ms = 150.0;
};

// Reads a `vad` section (config/speaker.yaml: speaker.vad); absent keys keep the defaults above.
//   method: webrtc | energy,  min_level_dbfs, webrtc_likelihood: very_low | low | moderate | high,
//   energy_threshold_db, floor_rise_db_per_s, hangover_ms
VadConfig load_vad_config(const config::Section& vad);

// Level of a frame in dBFS (see the header comment); -200 for an all-zero frame.
double frame_level_dbfs(std::span<const float> frame);

class VoiceActivityDetector {
 public:
  // Throws std::invalid_argument for a rate the method cannot take (webrtc: 8/16/32/48 kHz).
  VoiceActivityDetector(const VadConfig& config, int sample_rate_hz);
  ~VoiceActivityDetector();
  VoiceActivityDetector(VoiceActivityDetector&&) noexcept;
  VoiceActivityDetector& operator=(VoiceActivityDetector&&) noexcept;

  int sample_rate_hz() const;
  // 10 ms of samples.
  int frame_samples() const;
  // Is this frame (exactly frame_samples() samples) speech? Frames must be consecutive.
  bool process(std::span<const float> frame);
  // Labels of the consecutive whole frames of `signal` (a shorter tail is not labelled).
  std::vector<bool> label(std::span<const float> signal);
  // Forgets the stream (after a gap in the input).
  void reset();
  // "webrtc (very low likelihood), 8000 Hz, min -55 dBFS" for logs.
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigtrack::speaker

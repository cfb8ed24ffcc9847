#pragma once
// The tunables of the front end's first two steps (issue 4, Processing 1-2): the STFT, the
// adaptive noise floor and the spectral peaks. Defaults are the papers' numbers where the papers
// give one, and ours (with the reason) where they are silent. load_spectrum_config() reads them
// from the `audition` section of config/sound.yaml.

#include <string>

#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {

enum class WindowKind { kHann, kBlackman };

// "hann" / "blackman"; throws std::invalid_argument for anything else.
WindowKind window_kind_from_name(const std::string& name);
const char* window_kind_name(WindowKind kind);

struct StftConfig {
  // Both papers: "48 KHz and 16-bit quantization" (audition.sample_rate_hz).
  int sample_rate_hz = 48000;
  // The input's channel count (the source's format, not a tunable): 0 = left ear, 1 = right ear,
  // 2 and 3 (optional) the inner "body" microphones for motor-noise cancellation.
  int channels = 2;
  // Paper 1 §6: "we prefer frequency resolution over the time resolution by increasing the points
  // of FFT". Ours: 4096 points = 85 ms at 48 kHz, 11.7 Hz bins, so a Hann main lobe (+-2 bins,
  // +-23 Hz) resolves the harmonics of an 80 Hz voice and of two voices 30 Hz apart.
  // Even (the phase reference is the frame's centre sample, frame_size / 2).
  int frame_size = 4096;
  // Hop = the event cycle: node.cycle_ms (paper 2, Table 2: 30 ms = 1440 samples; paper 1: 40 ms).
  int hop_size = 1440;
  // Ours: Hann (-31 dB side lobes, the narrowest main lobe of the usual windows); Blackman
  // (-58 dB) when loud stationary tones would otherwise raise side-lobe peaks.
  WindowKind window = WindowKind::kHann;
};

// The floor "automatically determined by the stable auditory conditions of the room" (both
// papers). Ours: per bin, the recursive mean of the frames that look like noise (Hirsch and
// Ehrlicher 1995: a frame updates the mean only while its power is below floor * update_below),
// a slow rise otherwise (so a room that gets louder is learned), and a cap at the recent minimum
// of the lightly smoothed power plus cap_above_min_db (so the floor does not creep up into
// speech that goes on without a pause, and a floor that started on loud speech is held within
// that of the noise once the smoothed power has fallen to it). See noise_floor.hpp.
struct NoiseFloorConfig {
  double time_constant_ms = 300.0;  // ours: +-0.7 dB per-bin fluctuation on noise, 1 s settling
  double update_below_db = 7.0;     // ours: 5x the floor; a noise bin exceeds it < 0.7 % of frames
  double rise_db_per_s = 5.0;       // ours: a 20 dB louder room is learned in about 3 s
  double min_window_ms = 1500.0;    // Martin (2001)'s minimum-statistics window, 1.5 s
  int min_sub_windows = 5;          // ...searched in sub-windows as Martin does (ours: 5 x 0.3 s)
  double min_smoothing_ms = 75.0;   // ours: S averages about 2.5 frames before its minimum
  double cap_above_min_db = 6.0;    // ours: just above the noise minimum's spread (see .hpp)
  double min_power = 1e-14;         // ours: -140 dB re full scale, digital silence
};

struct PeakConfig {
  // Both papers: peaks "between 90 Hz and 3 KHz" (audition.peaks.min_hz / max_hz).
  double min_hz = 90.0;
  double max_hz = 3000.0;
  // "more than the threshold": ours, 8 dB over the floor. A noise bin (exponential or Gamma(2)
  // power) exceeds 6.3x its mean in < 0.2 % of frames, so white noise gives at most about 0.1
  // false peaks per frame in 90 Hz - 3 kHz (250 bins, a third of them local maxima).
  double min_snr_db = 8.0;
  // Ours: a peak is a maximum over +-1 bin. Sampled at whole bins, the transform of one
  // stationary partial falls monotonically outside its main lobe (Hann: |W(j - d)| =
  // |sin(pi d)| / (pi |j - d| |1 - (j - d)^2|)), so side lobes make no peaks, and two partials
  // 2.5 bins (30 Hz) apart stay two peaks (with +-2 bins the weaker would be lost).
  int neighbourhood_bins = 1;
  // Ours: at most this many peaks (the strongest) per frame: bounds the grouping's cost.
  int max_peaks = 80;
  // Ours: a peak's rise (its onset cue) is its power over the power at its bin this long before.
  double onset_lookback_ms = 90.0;
};

struct SpectrumConfig {
  StftConfig stft;
  NoiseFloorConfig noise_floor;
  PeakConfig peaks;
};

// Throw std::invalid_argument naming the field when a value is out of its range or the fields
// disagree (frame_size < hop_size, max_hz above Nyquist, ...).
void validate(const StftConfig& config);
void validate(const SpectrumConfig& config);

// Reads `audition` (the section of config/sound.yaml): sample_rate_hz, peaks.{min_hz, max_hz,
// min_snr_db, neighbourhood_bins, max_peaks, onset_lookback_ms}, stft.{frame_size, window},
// noise_floor.{...}. Keys that are absent keep the defaults above. The hop is the node's event
// cycle (node.cycle_ms, read by the caller); `channels` is the input's. Throws
// config::ConfigError at the offending key.
SpectrumConfig load_spectrum_config(const config::Section& audition, double cycle_ms,
                                    int channels = 2);

}  // namespace sigtrack::audition

#pragma once
// Spectral peaks (issue 4, step 2; paper 1 §4.1: "a peak is extracted by a band-pass filter,
// which passes a frequency between 90 Hz and 3 KHz if its power is a local maximum and more than
// the threshold", the threshold being the room's adaptive floor).
//
// Peaks are found on the ears' mean power P[k] = (|X_L[k]|^2 + |X_R[k]|^2) / 2 (channels 0 and 1
// of the STFT), so both ears share one set of peaks ("a pair of harmonic structures"):
// - local maximum over +-neighbourhood_bins, in [min_hz, max_hz], P > floor * min_snr;
// - frequency by quadratic interpolation of ln P at k-1, k, k+1 (for a Hann window the bias is
//   below 0.016 bin, the peak power's below 0.33 dB: closed-form Hann transform, large N);
// - the complex left/right values are those of bin k, both scaled by the same real factor
//   sqrt(P_interpolated / P[k]): the power reads the interpolated peak while the interaural phase
//   and level ratio are left exactly as measured (for a stationary partial the cross-spectrum
//   phase at any bin of its main lobe is 2 pi f tau at the partial's own frequency f);
// - SNR over the floor at bin k, and the rise over the same bin onset_lookback_ms before.

#include <complex>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "sigtrack/audition/noise_floor.hpp"
#include "sigtrack/audition/spectrum_config.hpp"
#include "sigtrack/audition/stft.hpp"
#include "sigtrack/clock/clock.hpp"

namespace sigtrack::audition {

struct SpectralPeak {
  int bin = 0;                 // the STFT bin of the local maximum
  double frequency_hz = 0.0;   // sub-bin interpolated
  double power = 0.0;          // interpolated peak of P (the ears' mean |X|^2, STFT scaling)
  double floor_power = 0.0;    // the noise floor at `bin`
  double snr_db = 0.0;         // 10 log10(power / floor_power)
  double rise_db = 0.0;        // 10 log10(power / P[bin] onset_lookback_ms before)
  std::complex<double> left;   // X_L at `bin`, scaled to the interpolated peak (see above)
  std::complex<double> right;  // X_R likewise
};

// Each bin first_bin + i (i < nearest.size(), `nearest` sized by the caller) within lobe_bins of a
// peak (a Hann main lobe is +-2 bins): the index in `peaks` of the nearest one, the first of two
// equally near; -1 for a bin no peak's lobe reaches. `distance` is scratch.
void nearest_peaks(std::span<const SpectralPeak> peaks, int first_bin, int lobe_bins,
                   std::vector<int>& nearest, std::vector<int>& distance);

struct PeakFrame {
  std::uint64_t frame_index = 0;
  std::uint64_t first_sample_index = 0;
  clock::Nanos capture_time_ns = 0;  // of the frame's first sample (StftFrame)
  clock::Nanos centre_time_ns = 0;
  std::vector<SpectralPeak> peaks;  // ascending frequency
  // The ears' mean power above the room's floor, max(P - floor, 0), per bin from
  // spectrum_first_bin (the band +- the peak neighbourhood): what a multi-F0 estimator reads
  // (audition/harmonics/multi_f0.hpp). All zero on the first frame, which only teaches the floor.
  std::vector<float> above_floor_power;
  int spectrum_first_bin = 0;
  double bin_hz = 0.0;
  double sample_rate_hz = 0.0;
};

class PeakDetector {
 public:
  // Throws std::invalid_argument for a bad config (validate()).
  explicit PeakDetector(const SpectrumConfig& config);

  // The peaks of `frame`, judged against the floor learned from the frames before it; then
  // the floor learns this frame.
  PeakFrame process(const StftFrame& frame);
  // Same, filling `out` (reuses its storage).
  void process(const StftFrame& frame, PeakFrame& out);

  // The floor at an STFT bin in [first_bin(), last_bin()].
  double floor_power(int bin) const { return floor_.floor(bin - first_bin_); }
  const NoiseFloor& noise_floor() const { return floor_; }
  int first_bin() const { return first_bin_; }  // bins the floor is kept for (band + margin)
  int last_bin() const { return last_bin_; }
  double bin_hz() const { return bin_hz_; }
  const SpectrumConfig& config() const { return config_; }

 private:
  SpectrumConfig config_;
  double bin_hz_;
  int first_bin_;  // first bin of P kept (lowest band bin - neighbourhood, >= 1)
  int last_bin_;
  int band_first_;  // bins that may be peaks
  int band_last_;
  double min_snr_;
  int lookback_frames_;
  NoiseFloor floor_;
  std::vector<float> power_;             // P over [first_bin_, last_bin_]
  std::deque<std::vector<float>> past_;  // P of the last lookback_frames_ frames, oldest first
  std::vector<SpectralPeak> candidates_;
};

}  // namespace sigtrack::audition

#pragma once
// Mel-frequency cepstral coefficients (issue 6: "MFCC features with FFTW (mel filterbank, log,
// DCT, deltas, cepstral mean normalisation)"), the usual front end of GMM speaker recognition
// (Reynolds & Rose 1995; Reynolds, Quatieri & Dunn 2000):
//   pre-emphasis y[n] = x[n] - a x[n-1] -> Hamming-windowed frames -> |FFT|^2 (FFTW)
//   -> triangular filters equally spaced on the mel scale, mel = 2595 log10(1 + f/700)
//   -> log -> DCT-II (FFTW's REDFT10, orthonormal) -> c1..cN (c0, the frame's loudness, is
//   left out: it says how far the talker is, not who it is)
//   -> deltas by linear regression over +-K frames (Furui 1986),
//      d_t = sum_k k (c_{t+k} - c_{t-k}) / (2 sum_k k^2), edge frames replicated
//   -> normalisation over a segment: subtract the mean (CMN removes a fixed channel: the
//      microphone, the room's colouring, the head's transfer function), optionally divide by
//      the standard deviation too (CMVN).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/speaker/feature_matrix.hpp"

namespace sigtrack::speaker {

struct MfccConfig {
  int sample_rate_hz = 8000;
  double frame_ms = 25.0;
  double hop_ms = 10.0;
  double preemphasis = 0.97;
  int mel_filters = 24;
  double min_hz = 100.0;
  double max_hz = 3800.0;
  int cepstra = 19;          // c1..c19
  int delta_window = 2;      // K; 0 = no deltas
  double log_floor = 1e-10;  // mel energies below this are taken as this before the log
  // When > 0, each frame's log mel energies are floored at (its largest - dynamic_range_db):
  // spectral valleys, where noise first shows, look alike in clean and noisy speech.
  double dynamic_range_db = 0.0;
  // Noise subtraction in the mel domain (Boll 1979 with Berouti et al. 1979's over-subtraction
  // and floor), the noise of each band by minimum statistics (Martin 2001, simplest form): the
  // minimum over the last noise_window_ms of the band's energy smoothed over frames, times
  // noise_bias (a minimum underestimates the mean). E' = max(E - over_subtraction N,
  // spectral_floor E). Off when noise_window_ms is 0.
  double noise_window_ms = 0.0;
  double noise_smoothing = 0.85;  // first-order smoothing of each band's energy per frame
  double noise_bias = 1.5;
  double over_subtraction = 2.0;
  double spectral_floor = 0.05;
};

enum class Normalisation { kNone, kMean, kMeanVariance };

// Reads the feature keys of a section (config/speaker.yaml: speaker.features); absent keys keep
// the defaults. Throws config::ConfigError for values out of range or inconsistent (max_hz
// above Nyquist, more cepstra than filters).
MfccConfig load_mfcc_config(const config::Section& features);
Normalisation load_normalisation(const config::Section& features);  // key `normalisation`

double hz_to_mel(double hz);
double mel_to_hz(double mel);

class MfccExtractor {
 public:
  // Throws std::invalid_argument for an inconsistent config.
  explicit MfccExtractor(const MfccConfig& config);
  ~MfccExtractor();
  MfccExtractor(MfccExtractor&&) noexcept;
  MfccExtractor& operator=(MfccExtractor&&) noexcept;

  const MfccConfig& config() const;
  int frame_samples() const;  // frame_ms at the rate (200 at 8 kHz)
  int hop_samples() const;    // hop_ms at the rate (80)
  int fft_size() const;       // the next power of two >= frame_samples()
  int static_dims() const;    // cepstra
  int dims() const;           // cepstra * (1 + deltas)
  // Frames a signal of `samples` samples gives: 1 + (samples - frame) / hop, or 0.
  std::size_t frame_count(std::size_t samples) const;

  // The static cepstra of one frame of already pre-emphasised samples (frame_samples()); frames
  // must come in order (the noise estimate follows them). Not thread-safe: the extractor owns
  // the FFT buffers.
  void static_cepstra(std::span<const float> preemphasised_frame, std::span<float> out);
  // Static cepstra of every frame of a signal (pre-emphasis starts from x[-1] = 0).
  FeatureMatrix compute_static(std::span<const float> signal);
  // compute_static + deltas: the features of a whole signal.
  FeatureMatrix compute(std::span<const float> signal);

  // Forgets the noise estimate (a new recording; compute() does it itself).
  void reset();

  // The triangular filters, mel_filters x (fft_size/2 + 1) weights, for tests.
  std::vector<std::vector<float>> filterbank() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Appends the regression deltas over +-window frames to static features (window 0: a copy).
FeatureMatrix append_deltas(const FeatureMatrix& statics, int window);
// One delta frame from 2K+1 static rows, centre at rows[K] (streaming form of append_deltas).
void delta_frame(std::span<const float* const> rows, int dims, std::span<float> out);

// Normalises the rows of a segment in place (no-op for fewer than 2 rows with kMeanVariance).
void normalise(FeatureMatrix& features, Normalisation how);

// "mfcc 8000 Hz, 25/10 ms, pre 0.97, 24 mel 100-3800 Hz, c1-c19, deltas +-2" for logs, and the
// fingerprint a speaker database keeps so that models are never scored with other features.
std::string describe(const MfccConfig& config);
std::string describe(Normalisation how);

}  // namespace sigtrack::speaker

#pragma once
// Short-time Fourier transform of the ear (and inner) microphone channels (issue 4, step 1;
// paper 1 §4.1 "its spectrogram is calculated by Fast Fourier Transforms").
//
// Fed with blocks of interleaved samples of any size (a ring of one frame per channel), it
// emits a frame every hop_size samples once frame_size samples are in. Conventions:
// - Time stamps: capture_time_ns is the capture time of the frame's FIRST sample, taken from the
//   block that sample came in (block.capture_time_ns + its offset in the block at the sample
//   rate), so blocks of any size, and blocks whose times jump (an xrun, a resync), stamp
//   correctly. centre_time_ns is the time of sample frame_size / 2, the phase reference below.
// - Scaling: X[k] = (2 / sum w) sum_n w[n] x[n] e^{-j 2 pi k (n - N/2) / N}, so a sinusoid of
//   amplitude A centred on a bin reads |X[k]| = A, and arg X[k] is its phase at the frame's
//   centre sample (the windowed frame is rotated by N/2 before the FFT).
// - inverse_frame() undoes it (with the synthesis window for weighted overlap-add).

#include <complex>
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "sigtrack/audition/real_fft.hpp"
#include "sigtrack/audition/spectrum_config.hpp"
#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/audio_source.hpp"

namespace sigtrack::audition {

struct StftFrame {
  std::uint64_t index = 0;               // 0, 1, 2, ... since the stream's start
  std::uint64_t first_sample_index = 0;  // index * hop_size: the stream position of sample 0
  clock::Nanos capture_time_ns = 0;      // capture time of the frame's first sample
  clock::Nanos centre_time_ns = 0;       // capture time of sample frame_size / 2
  int channels = 0;
  int bins = 0;                             // frame_size / 2 + 1
  std::vector<std::complex<float>> values;  // channel-major: values[c * bins + k]

  std::span<const std::complex<float>> channel(int c) const {
    return {values.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(bins),
            static_cast<std::size_t>(bins)};
  }
};

// The analysis window of `kind`, periodic (DFT-even), length n.
std::vector<float> make_window(WindowKind kind, int n);

// |W(d)| / W(0): the window's transform magnitude d bins from a partial's frequency, in the
// large-N closed form (Hann: sinc(d) / (1 - d^2); Blackman: its three shifted sincs). The main
// lobe is |d| < 2 (Hann), |d| < 3 (Blackman).
double window_transform(WindowKind kind, double d);

class Stft {
 public:
  using FrameSink = std::function<void(const StftFrame&)>;

  // Throws std::invalid_argument for a bad config (see validate()).
  explicit Stft(const StftConfig& config);

  // Appends interleaved samples (config.channels per sample frame) captured from
  // capture_time_ns (time of the block's first sample frame) and calls `sink` for every frame
  // completed, in order. The frame passed is reused: copy what you keep. Returns how many.
  // Throws std::invalid_argument when the sample count is not a multiple of the channels.
  std::size_t push(clock::Nanos capture_time_ns, std::span<const float> interleaved,
                   const FrameSink& sink);
  // Same, returning copies of the frames completed.
  std::vector<StftFrame> push(clock::Nanos capture_time_ns, std::span<const float> interleaved);
  // An AudioBlock from a source; throws std::invalid_argument when its rate or channel count
  // is not the configured one (saying what was found and what is expected).
  std::vector<StftFrame> push(const sources::AudioBlock& block);

  // The time signal of one channel of a spectrum in this STFT's scaling, multiplied by the
  // synthesis window (the analysis window again), for weighted overlap-add: out has frame_size
  // samples, out[n] = w[n] * x[n]. Summing these at their frames' positions and dividing by
  // synthesis_norm() reconstructs the signal exactly when nothing was changed. It has its own
  // FFT buffers, so it may be called from a FrameSink while push() is running.
  void inverse_frame(std::span<const std::complex<float>> spectrum, std::span<float> out);
  // sum over the frames m covering stream sample s of w[s - m hop]^2 (frames start at m hop,
  // m >= 0): the weighted overlap-add normaliser of sample s.
  double synthesis_norm(std::uint64_t s) const;

  const StftConfig& config() const { return config_; }
  int bins() const { return config_.frame_size / 2 + 1; }
  double bin_hz() const {
    return static_cast<double>(config_.sample_rate_hz) / static_cast<double>(config_.frame_size);
  }
  double frame_period_s() const {
    return static_cast<double>(config_.hop_size) / static_cast<double>(config_.sample_rate_hz);
  }
  const std::vector<float>& window() const { return window_; }
  std::uint64_t samples_pushed() const { return samples_pushed_; }
  std::uint64_t frames_emitted() const { return next_frame_index_; }

 private:
  struct Anchor {
    std::uint64_t sample_index;    // stream index of a block's first sample frame
    clock::Nanos capture_time_ns;  // its capture time
  };

  void emit_frame(const FrameSink& sink);
  clock::Nanos time_of(std::uint64_t sample_index) const;

  StftConfig config_;
  std::vector<float> window_;             // w[n]
  std::vector<float> scaled_window_;      // w[n] * 2 / sum w
  std::vector<double> window_squared_;    // w[n]^2, for synthesis_norm()
  float inverse_scale_ = 0.0F;            // undoes 2 / sum w and FFTW's factor N
  RealFft fft_;                           // forward transforms of push()
  RealFft inverse_fft_;                   // inverse_frame()'s
  std::vector<std::vector<float>> ring_;  // per channel, the last frame_size samples
  std::uint64_t samples_pushed_ = 0;
  std::uint64_t next_frame_index_ = 0;
  std::deque<Anchor> anchors_;
  StftFrame frame_;
};

}  // namespace sigtrack::audition

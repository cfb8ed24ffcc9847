#pragma once
// Resampling to the feature rate with libsoxr (issue 6: "audio of another rate: resampled"):
// its high-quality preset, a linear-phase band-limited filter, one channel of float.
#include <memory>
#include <span>
#include <vector>

namespace sigtrack::speaker {

// Streaming: output sample k is the signal at time k / output_rate from the first input
// sample on (soxr keeps the phase; it holds back the filter's look-ahead until flush()).
class Resampler {
 public:
  // Throws std::invalid_argument for a rate <= 0, std::runtime_error if soxr refuses.
  Resampler(int input_rate_hz, int output_rate_hz);
  ~Resampler();
  Resampler(Resampler&&) noexcept;
  Resampler& operator=(Resampler&&) noexcept;

  int input_rate_hz() const { return input_rate_hz_; }
  int output_rate_hz() const { return output_rate_hz_; }
  bool passthrough() const { return input_rate_hz_ == output_rate_hz_; }

  // Appends what the input makes available to `out`.
  void process(std::span<const float> in, std::vector<float>& out);
  // Appends the held-back tail; the stream starts afresh after it.
  void flush(std::vector<float>& out);

 private:
  struct Impl;
  int input_rate_hz_;
  int output_rate_hz_;
  std::unique_ptr<Impl> impl_;
};

// A whole signal at once (the same filter).
std::vector<float> resample(std::span<const float> in, int input_rate_hz, int output_rate_hz);

}  // namespace sigtrack::speaker

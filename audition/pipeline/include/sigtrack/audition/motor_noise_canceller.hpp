#pragma once
// Active audition (paper 1 §4.1, paper 2 §3.1): while the body turns, its motor is the loudest
// thing the ears hear, and harmonic grouping would localize the gear whine as a talker. SIG
// cancels it with the two inner microphones, which sit inside the body's cover and hear mostly
// the motor. We do it with a normalised LMS filter per ear whose references are the two inner
// channels: the filter learns the path inner mics -> ear for the motor noise and subtracts its
// prediction. It adapts only while the motor moves (motor state), so the talkers' own leakage
// into the inner mics — present all the time — is not learned as "noise" while the body is still.

#include <cstddef>
#include <vector>

namespace sigtrack::audition {

struct MotorNoiseCancellerConfig {
  std::size_t taps = 32;  // per reference channel; ours: the paths inside a head are short
  double step = 0.02;     // NLMS step mu in (0, 2); ours: time constant ~taps/mu samples (~70 ms)
                          // and misadjustment ~mu/2, so speech is not tracked as noise
  double regularization = 1e-8;  // added to the reference power; ours: silence-safe
};

class MotorNoiseCanceller {
 public:
  explicit MotorNoiseCanceller(const MotorNoiseCancellerConfig& config);

  // `frames` frames of 4 interleaved channels (left ear, right ear, inner left, inner right).
  // Writes the two cleaned ear channels, interleaved, to `ears_out` (2 * frames values).
  // adapt = the motor is moving: learn the noise path; otherwise filter with what was learned.
  void process(const float* interleaved4, std::size_t frames, bool adapt, float* ears_out);

  void reset();

 private:
  MotorNoiseCancellerConfig config_;
  // history_[r] holds the last `taps` samples of reference r, newest first (a delay line
  // doubled in size so that a contiguous window is always available).
  std::vector<double> history_[2];
  std::size_t head_ = 0;
  std::vector<double> weights_[2][2];  // [ear][reference]
  double reference_power_ = 0.0;
};

}  // namespace sigtrack::audition

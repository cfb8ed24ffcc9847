#pragma once
// Motor noise while the body turns, and the two inner body microphones (channels 3-4) that
// SIG uses to cancel it (paper 1: the inner mics hear mostly the motors, the ears mostly the
// world). A simple model, not a recording: gear whine whose pitch follows the speed plus
// broadband noise, both scaled by |yaw rate|.
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "sigtrack/sim/binaural.hpp"

namespace sigtrack::sim {

struct MotorNoiseOptions {
  std::function<double(double t_s)> yaw_rate_deg_s_at;  // empty = the body never turns
  double full_speed_deg_s = 60.0;       // the levels below are at this speed, linear in |rate|
  double ear_rms = 0.002;               // motor noise in each ear at full speed (weak: outside)
  double inner_rms = 0.02;              // in each inner mic at full speed (strong: inside)
  double whine_hz_at_full_speed = 600;  // gear whine fundamental; 3 harmonics
  double whine_fraction = 0.5;          // share of the power in the whine, rest broadband
  double inner_talker_gain = 0.1;       // the cover lets -20 dB of the world into the inner mics
  std::uint64_t seed = 1;
};

struct BodyMicSignals {
  std::vector<float> inner_left;
  std::vector<float> inner_right;
};

// The streaming form of motor_noise / add_motor_noise: the yaw rate is read as the samples are
// made (every millisecond, at the end of each millisecond step, interpolated in between), so a
// live caller can give the body's rate at render time. Offline, the loops below use it.
class MotorNoiseStream {
 public:
  // From sample `start_sample` on (the rate is read at start_sample / fs first).
  MotorNoiseStream(int fs, MotorNoiseOptions options, std::size_t start_sample = 0);

  std::size_t next_sample() const { return next_; }
  // The next out.size() samples of the motor noise source (unit RMS at full speed).
  void generate(std::span<float> out);
  // Adds the motor noise (ear level) to the next samples of both ears and writes the inner mics:
  // the ears' signal through the cover plus the noise at inner level. All spans the same size.
  void mix(std::span<float> left, std::span<float> right, std::span<float> inner_left,
           std::span<float> inner_right);

 private:
  float next_noise_sample();

  int fs_;
  MotorNoiseOptions options_;
  std::size_t next_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  double harmonic_amp_ = 0.0, noise_amp_ = 0.0;
  double phase_ = 0.0;  // integrated so the whine glides with the speed, no phase jumps
  std::size_t step_ = 1, in_step_ = 0;
  double rate_a_ = 0.0, rate_b_ = 0.0;
  // The last kMaxOffset noise samples (the mics hear the motor a few samples apart).
  static constexpr std::size_t kMaxOffset = 11;
  std::vector<float> recent_;
  std::vector<float> scratch_;
};

// The motor noise source (mono, unit RMS at full speed) for `samples` samples at `fs`.
std::vector<float> motor_noise(std::size_t samples, int fs, const MotorNoiseOptions& options);

// Adds the motor noise (at ear level) to both ears and returns the inner mics: the ears'
// talker signal through the cover plus the motor noise at inner level. Deterministic for a seed.
BodyMicSignals add_motor_noise(StereoSignal& ears, const MotorNoiseOptions& options);

}  // namespace sigtrack::sim

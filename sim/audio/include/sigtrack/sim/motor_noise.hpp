#pragma once
// Motor noise while the body turns, and the two inner body microphones (channels 3-4) that
// SIG uses to cancel it (paper 1: the inner mics hear mostly the motors, the ears mostly the
// world). A simple model, not a recording: gear whine whose pitch follows the speed plus
// broadband noise, both scaled by |yaw rate|.
#include <cstdint>
#include <functional>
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

// The motor noise source (mono, unit RMS at full speed) for `samples` samples at `fs`.
std::vector<float> motor_noise(std::size_t samples, int fs, const MotorNoiseOptions& options);

// Adds the motor noise (at ear level) to both ears and returns the inner mics: the ears'
// talker signal through the cover plus the motor noise at inner level. Deterministic for a seed.
BodyMicSignals add_motor_noise(StereoSignal& ears, const MotorNoiseOptions& options);

}  // namespace sigtrack::sim

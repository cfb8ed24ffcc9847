#include "sigtrack/sim/motor_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace sigtrack::sim {

std::vector<float> motor_noise(std::size_t samples, int fs, const MotorNoiseOptions& options) {
  std::vector<float> out(samples, 0.0F);
  if (!options.yaw_rate_deg_s_at || options.full_speed_deg_s <= 0.0) return out;
  std::mt19937_64 rng(options.seed ^ 0x4d07042ULL);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double whine = std::clamp(options.whine_fraction, 0.0, 1.0);
  // Three harmonics of equal power sum to the whine's share: amplitude sqrt(2 whine / 3) each.
  const double harmonic_amp = std::sqrt(2.0 * whine / 3.0);
  const double noise_amp = std::sqrt(1.0 - whine);
  double phase = 0.0;  // integrated so the whine glides with the speed, no phase jumps
  // The rate is read every millisecond and interpolated: a motor's speed changes smoothly.
  const auto step = static_cast<std::size_t>(std::max(1, fs / 1000));
  double rate_a = options.yaw_rate_deg_s_at(0.0);
  for (std::size_t n0 = 0; n0 < samples; n0 += step) {
    const double rate_b = options.yaw_rate_deg_s_at(static_cast<double>(n0 + step) / fs);
    for (std::size_t j = 0; j < step && n0 + j < samples; ++j) {
      const double f = static_cast<double>(j) / static_cast<double>(step);
      const double speed = std::abs(rate_a + f * (rate_b - rate_a)) / options.full_speed_deg_s;
      phase += 2.0 * std::numbers::pi * options.whine_hz_at_full_speed * speed / fs;
      const double tone = std::sin(phase) + std::sin(2.0 * phase) + std::sin(3.0 * phase);
      out[n0 + j] = static_cast<float>(speed * (harmonic_amp * tone + noise_amp * gauss(rng)));
    }
    rate_a = rate_b;
  }
  return out;
}

BodyMicSignals add_motor_noise(StereoSignal& ears, const MotorNoiseOptions& options) {
  const std::size_t n = std::min(ears.left.size(), ears.right.size());
  const std::vector<float> noise = motor_noise(n, ears.sample_rate_hz, options);
  BodyMicSignals inner{std::vector<float>(n), std::vector<float>(n)};
  // One motor, two paths: the inner mics sit beside it, the ears hear it through the cover.
  // Each mic gets the noise a few samples apart (different path lengths), not a copy.
  const std::size_t offsets[4] = {0, 7, 3, 11};
  auto delayed = [&](std::size_t i, std::size_t d) { return i >= d ? noise[i - d] : 0.0F; };
  for (std::size_t i = 0; i < n; ++i) {
    const float talker = 0.5F * (ears.left[i] + ears.right[i]);
    inner.inner_left[i] = static_cast<float>(options.inner_talker_gain * talker +
                                             options.inner_rms * delayed(i, offsets[2]));
    inner.inner_right[i] = static_cast<float>(options.inner_talker_gain * talker +
                                              options.inner_rms * delayed(i, offsets[3]));
    ears.left[i] += static_cast<float>(options.ear_rms * delayed(i, offsets[0]));
    ears.right[i] += static_cast<float>(options.ear_rms * delayed(i, offsets[1]));
  }
  return inner;
}

}  // namespace sigtrack::sim

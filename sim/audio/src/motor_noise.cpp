#include "sigtrack/sim/motor_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sigtrack::sim {
namespace {

// One motor, two paths: the inner mics sit beside it, the ears hear it through the cover.
// Each mic gets the noise a few samples apart (different path lengths), not a copy.
// Order: left ear, right ear, inner left, inner right.
constexpr std::size_t kOffsets[4] = {0, 7, 3, 11};

}  // namespace

MotorNoiseStream::MotorNoiseStream(int fs, MotorNoiseOptions options, std::size_t start_sample)
    : fs_(fs),
      options_(std::move(options)),
      next_(start_sample),
      rng_(options_.seed ^ 0x4d07042ULL),
      recent_(kMaxOffset, 0.0F) {
  const double whine = std::clamp(options_.whine_fraction, 0.0, 1.0);
  // Three harmonics of equal power sum to the whine's share: amplitude sqrt(2 whine / 3) each.
  harmonic_amp_ = std::sqrt(2.0 * whine / 3.0);
  noise_amp_ = std::sqrt(1.0 - whine);
  // The rate is read every millisecond and interpolated: a motor's speed changes smoothly.
  step_ = static_cast<std::size_t>(std::max(1, fs_ / 1000));
  if (options_.yaw_rate_deg_s_at)
    rate_a_ = options_.yaw_rate_deg_s_at(static_cast<double>(start_sample) / fs_);
}

float MotorNoiseStream::next_noise_sample() {
  if (!options_.yaw_rate_deg_s_at || options_.full_speed_deg_s <= 0.0) {
    ++next_;
    return 0.0F;
  }
  if (in_step_ == 0) rate_b_ = options_.yaw_rate_deg_s_at(static_cast<double>(next_ + step_) / fs_);
  const double f = static_cast<double>(in_step_) / static_cast<double>(step_);
  const double speed = std::abs(rate_a_ + f * (rate_b_ - rate_a_)) / options_.full_speed_deg_s;
  phase_ += 2.0 * std::numbers::pi * options_.whine_hz_at_full_speed * speed / fs_;
  const double tone = std::sin(phase_) + std::sin(2.0 * phase_) + std::sin(3.0 * phase_);
  const auto out = static_cast<float>(speed * (harmonic_amp_ * tone + noise_amp_ * gauss_(rng_)));
  if (++in_step_ == step_) {
    in_step_ = 0;
    rate_a_ = rate_b_;
  }
  ++next_;
  return out;
}

void MotorNoiseStream::generate(std::span<float> out) {
  for (auto& v : out) v = next_noise_sample();
}

void MotorNoiseStream::mix(std::span<float> left, std::span<float> right,
                           std::span<float> inner_left, std::span<float> inner_right) {
  const std::size_t n = left.size();
  // scratch_ = the last kMaxOffset samples, then this call's: delayed(i, d) = scratch_[K + i - d].
  scratch_.resize(kMaxOffset + n);
  std::copy(recent_.begin(), recent_.end(), scratch_.begin());
  generate(std::span<float>(scratch_).subspan(kMaxOffset));
  auto delayed = [&](std::size_t i, std::size_t d) { return scratch_[kMaxOffset + i - d]; };
  for (std::size_t i = 0; i < n; ++i) {
    const float talker = 0.5F * (left[i] + right[i]);
    inner_left[i] = static_cast<float>(options_.inner_talker_gain * talker +
                                       options_.inner_rms * delayed(i, kOffsets[2]));
    inner_right[i] = static_cast<float>(options_.inner_talker_gain * talker +
                                        options_.inner_rms * delayed(i, kOffsets[3]));
    left[i] += static_cast<float>(options_.ear_rms * delayed(i, kOffsets[0]));
    right[i] += static_cast<float>(options_.ear_rms * delayed(i, kOffsets[1]));
  }
  std::copy(scratch_.end() - kMaxOffset, scratch_.end(), recent_.begin());
}

std::vector<float> motor_noise(std::size_t samples, int fs, const MotorNoiseOptions& options) {
  std::vector<float> out(samples, 0.0F);
  MotorNoiseStream(fs, options).generate(out);
  return out;
}

BodyMicSignals add_motor_noise(StereoSignal& ears, const MotorNoiseOptions& options) {
  const std::size_t n = std::min(ears.left.size(), ears.right.size());
  BodyMicSignals inner{std::vector<float>(n), std::vector<float>(n)};
  MotorNoiseStream(ears.sample_rate_hz, options)
      .mix(std::span<float>(ears.left).first(n), std::span<float>(ears.right).first(n),
           inner.inner_left, inner.inner_right);
  return inner;
}

}  // namespace sigtrack::sim

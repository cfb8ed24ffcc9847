#include "sigtrack/audition/motor_noise_canceller.hpp"

#include <stdexcept>

namespace sigtrack::audition {

MotorNoiseCanceller::MotorNoiseCanceller(const MotorNoiseCancellerConfig& config)
    : config_(config) {
  if (config.taps == 0) throw std::invalid_argument("motor noise canceller: taps must be > 0");
  if (!(config.step > 0.0 && config.step < 2.0))
    throw std::invalid_argument("motor noise canceller: step must be in (0, 2)");
  reset();
}

void MotorNoiseCanceller::reset() {
  const std::size_t n = config_.taps;
  for (auto& h : history_) h.assign(2 * n, 0.0);
  for (auto& ear : weights_)
    for (auto& w : ear) w.assign(n, 0.0);
  head_ = 0;
  reference_power_ = 0.0;
}

void MotorNoiseCanceller::process(const float* interleaved4, std::size_t frames, bool adapt,
                                  float* ears_out) {
  const std::size_t n = config_.taps;
  for (std::size_t i = 0; i < frames; ++i) {
    const float* frame = interleaved4 + 4 * i;
    // Slide the delay lines: the newest sample at head_, mirrored at head_ + n.
    head_ = head_ == 0 ? n - 1 : head_ - 1;
    for (int r = 0; r < 2; ++r) {
      const double oldest = history_[r][head_];
      const double x = frame[2 + r];
      history_[r][head_] = x;
      history_[r][head_ + n] = x;
      // Running power of both reference windows (for the NLMS normalisation).
      reference_power_ += x * x - oldest * oldest;
    }
    if (reference_power_ < 0.0) reference_power_ = 0.0;  // rounding
    const double norm = config_.step / (config_.regularization + reference_power_);
    for (int ear = 0; ear < 2; ++ear) {
      double prediction = 0.0;
      for (int r = 0; r < 2; ++r) {
        const double* x = history_[r].data() + head_;
        const double* w = weights_[ear][r].data();
        for (std::size_t k = 0; k < n; ++k) prediction += w[k] * x[k];
      }
      const double error = frame[ear] - prediction;
      ears_out[2 * i + static_cast<std::size_t>(ear)] = static_cast<float>(error);
      if (!adapt) continue;
      // NLMS update: w += mu e x / (eps + |x|^2).
      const double g = norm * error;
      for (int r = 0; r < 2; ++r) {
        const double* x = history_[r].data() + head_;
        double* w = weights_[ear][r].data();
        for (std::size_t k = 0; k < n; ++k) w[k] += g * x[k];
      }
    }
  }
}

}  // namespace sigtrack::audition

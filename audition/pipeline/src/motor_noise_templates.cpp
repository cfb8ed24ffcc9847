#include "sigtrack/audition/motor_noise_templates.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sigtrack::audition {

MotorNoiseTemplates::MotorNoiseTemplates(const MotorNoiseTemplatesConfig& config,
                                         double frame_period_s)
    : config_(config) {
  if (!(frame_period_s > 0.0))
    throw std::invalid_argument("MotorNoiseTemplates: the frame period must be > 0 s");
  if (!(config.time_constant_ms > 0.0) || !(config.margin_db >= 0.0) ||
      !(config.band_deg_s >= 0.0) || !(config.max_speed_deg_s > 0.0))
    throw std::invalid_argument("MotorNoiseTemplates: bad config");
  beta_ = 1.0 - std::exp(-frame_period_s / (config.time_constant_ms / 1e3));
  margin_ = std::pow(10.0, config.margin_db / 10.0);
  templates_.resize(
      config.band_deg_s > 0.0
          ? static_cast<std::size_t>(std::ceil(config.max_speed_deg_s / config.band_deg_s)) + 1
          : 1);
}

std::size_t MotorNoiseTemplates::band_of(double speed_deg_s) const {
  if (templates_.size() == 1) return 0;
  const double b = std::floor(std::abs(speed_deg_s) / config_.band_deg_s);
  return std::min(templates_.size() - 1, static_cast<std::size_t>(std::max(0.0, b)));
}

void MotorNoiseTemplates::learn(std::span<const double> power, double speed_deg_s) {
  auto& t = templates_[band_of(speed_deg_s)];
  if (t.size() != power.size()) {
    t.assign(power.begin(), power.end());
    return;
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double p = power[k];
    if (p < t[k] * margin_)  // speech peaks over the motor do not raise its template
      t[k] += beta_ * (p - t[k]);
    else
      t[k] *= 1.0 + beta_;
  }
}

bool MotorNoiseTemplates::explains(int bin, double power, double speed_deg_s) const {
  const auto& t = templates_[band_of(speed_deg_s)];
  if (bin < 0 || static_cast<std::size_t>(bin) >= t.size()) return false;
  return power < margin_ * t[static_cast<std::size_t>(bin)];
}

double MotorNoiseTemplates::power(int bin, double speed_deg_s) const {
  const auto& t = templates_[band_of(speed_deg_s)];
  if (bin < 0 || static_cast<std::size_t>(bin) >= t.size()) return 0.0;
  return t[static_cast<std::size_t>(bin)];
}

std::size_t MotorNoiseTemplates::learned_bands() const {
  return static_cast<std::size_t>(std::count_if(templates_.begin(), templates_.end(),
                                                [](const auto& t) { return !t.empty(); }));
}

}  // namespace sigtrack::audition

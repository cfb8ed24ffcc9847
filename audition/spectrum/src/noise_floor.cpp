#include "sigtrack/audition/noise_floor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sigtrack::audition {
namespace {

double from_db(double db) { return std::pow(10.0, db / 10.0); }

}  // namespace

NoiseFloor::NoiseFloor(const NoiseFloorConfig& config, int bins, double frame_period_s)
    : config_(config) {
  if (bins <= 0) throw std::invalid_argument("NoiseFloor: bins must be > 0");
  if (!(frame_period_s > 0.0)) throw std::invalid_argument("NoiseFloor: frame period must be > 0");
  const double hop_ms = frame_period_s * 1000.0;
  beta_ = 1.0 - std::exp(-hop_ms / config.time_constant_ms);
  smooth_ = std::exp(-hop_ms / config.min_smoothing_ms);
  rise_ = from_db(config.rise_db_per_s * frame_period_s);
  update_below_ = from_db(config.update_below_db);
  cap_ = from_db(config.cap_above_min_db);
  sub_windows_ = config.min_sub_windows;
  const double window_frames = config.min_window_ms / hop_ms;
  sub_window_frames_ =
      std::max(1, static_cast<int>(std::ceil(window_frames / static_cast<double>(sub_windows_))));
  const auto n = static_cast<std::size_t>(bins);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  floor_.assign(n, config.min_power);
  smoothed_.assign(n, 0.0);
  current_min_.assign(n, kInf);
  stored_min_.assign(n * static_cast<std::size_t>(sub_windows_), kInf);
  window_min_.assign(n, kInf);
}

void NoiseFloor::update(std::span<const float> power) {
  const std::size_t n = floor_.size();
  if (power.size() != n) {
    throw std::invalid_argument("NoiseFloor::update: expected " + std::to_string(n) +
                                " bins, got " + std::to_string(power.size()));
  }
  const double min_power = config_.min_power;
  if (frames_ == 0) {
    for (std::size_t k = 0; k < n; ++k) {
      const double p = power[k];
      floor_[k] = std::max(p, min_power);
      smoothed_[k] = p;
      current_min_[k] = p;
    }
  } else {
    // Warm-up: the first 1/beta frames are averaged outright (a running mean), so the floor does
    // not start from one frame's random power (or stay there, gated out by its own low value).
    const double warm_beta = 1.0 / static_cast<double>(frames_ + 1);
    const bool warming = warm_beta > beta_;
    for (std::size_t k = 0; k < n; ++k) {
      const double p = power[k];
      double s = smoothed_[k] = smooth_ * smoothed_[k] + (1.0 - smooth_) * p;
      double& cur = current_min_[k];
      if (s < cur) cur = s;
      s = std::min(cur, window_min_[k]);
      double f = floor_[k];
      if (warming) {
        f += warm_beta * (p - f);
      } else if (p < f * update_below_) {
        f += beta_ * (p - f);
      } else {
        f *= rise_;
      }
      f = std::min(f, cap_ * s);
      floor_[k] = std::max(f, min_power);
    }
  }
  ++frames_;
  // Martin (2001)'s sub-window search: keep the minima of the last sub_windows_ sub-windows.
  if (++sub_window_fill_ == sub_window_frames_) {
    sub_window_fill_ = 0;
    const auto u = static_cast<std::size_t>(sub_windows_);
    const auto slot = static_cast<std::size_t>(next_stored_);
    for (std::size_t k = 0; k < n; ++k) {
      stored_min_[k * u + slot] = current_min_[k];
      current_min_[k] = std::numeric_limits<double>::infinity();
      const double* m = &stored_min_[k * u];
      window_min_[k] = *std::min_element(m, m + u);
    }
    next_stored_ = (next_stored_ + 1) % sub_windows_;
  }
}

}  // namespace sigtrack::audition

#include "sigtrack/audition/peaks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sigtrack::audition {
namespace {

double to_db(double ratio) { return 10.0 * std::log10(ratio); }

int frames_for(double ms, double frame_period_s) {
  return std::max(1, static_cast<int>(std::lround(ms / (frame_period_s * 1000.0))));
}

// The bins that may be peaks, and those P is kept for (plus the neighbourhood either side).
// Peaks need k-1 and k+1 for the interpolation: 1 <= k <= bins - 2.
struct BandBins {
  int band_first, band_last, first, last;
};
BandBins band_bins(const SpectrumConfig& c) {
  validate(c);
  const int bins = c.stft.frame_size / 2 + 1;
  const double hz = static_cast<double>(c.stft.sample_rate_hz) / c.stft.frame_size;
  const int nb = c.peaks.neighbourhood_bins;
  BandBins b{};
  b.band_first = std::max(1, static_cast<int>(std::ceil(c.peaks.min_hz / hz)));
  b.band_last = std::min(bins - 2, static_cast<int>(std::floor(c.peaks.max_hz / hz)));
  b.first = std::max(0, b.band_first - nb);
  b.last = std::min(bins - 1, b.band_last + nb);
  return b;
}

}  // namespace

PeakDetector::PeakDetector(const SpectrumConfig& config)
    : config_(config),
      bin_hz_(static_cast<double>(config.stft.sample_rate_hz) / config.stft.frame_size),
      first_bin_(band_bins(config).first),
      last_bin_(band_bins(config).last),
      band_first_(band_bins(config).band_first),
      band_last_(band_bins(config).band_last),
      min_snr_(std::pow(10.0, config.peaks.min_snr_db / 10.0)),
      lookback_frames_(
          frames_for(config.peaks.onset_lookback_ms,
                     static_cast<double>(config.stft.hop_size) / config.stft.sample_rate_hz)),
      floor_(config.noise_floor, last_bin_ - first_bin_ + 1,
             static_cast<double>(config.stft.hop_size) / config.stft.sample_rate_hz),
      power_(static_cast<std::size_t>(last_bin_ - first_bin_ + 1), 0.0F) {}

PeakFrame PeakDetector::process(const StftFrame& frame) {
  PeakFrame out;
  process(frame, out);
  return out;
}

void PeakDetector::process(const StftFrame& frame, PeakFrame& out) {
  if (frame.channels < 2 || frame.bins != config_.stft.frame_size / 2 + 1) {
    throw std::invalid_argument("PeakDetector::process: the frame is not of this STFT (" +
                                std::to_string(frame.channels) + " channels, " +
                                std::to_string(frame.bins) + " bins)");
  }
  out.frame_index = frame.index;
  out.first_sample_index = frame.first_sample_index;
  out.capture_time_ns = frame.capture_time_ns;
  out.centre_time_ns = frame.centre_time_ns;
  out.peaks.clear();

  const auto left = frame.channel(0);
  const auto right = frame.channel(1);
  for (int k = first_bin_; k <= last_bin_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    power_[static_cast<std::size_t>(k - first_bin_)] =
        0.5F * (std::norm(left[i]) + std::norm(right[i]));
  }
  const auto p_at = [this](int k) {
    return static_cast<double>(power_[static_cast<std::size_t>(k - first_bin_)]);
  };

  candidates_.clear();
  const int nb = config_.peaks.neighbourhood_bins;
  const bool have_floor = floor_.frames() > 0;  // the first frame only teaches the floor
  const bool have_lookback = static_cast<int>(past_.size()) == lookback_frames_;
  for (int k = band_first_; have_floor && k <= band_last_; ++k) {
    const double p = p_at(k);
    const double floor = floor_.floor(k - first_bin_);
    if (!(p > floor * min_snr_)) continue;
    bool is_max = true;
    for (int j = 1; j <= nb && is_max; ++j) {
      if (k - j >= first_bin_ && !(p_at(k - j) < p)) is_max = false;
      if (k + j <= last_bin_ && !(p_at(k + j) <= p)) is_max = false;
    }
    if (!is_max) continue;
    // Quadratic interpolation of ln P through k-1, k, k+1 (guarded against exact zeros).
    const double tiny = p * 1e-12;
    const double a = std::log(std::max(p_at(k - 1), tiny));
    const double b = std::log(p);
    const double c = std::log(std::max(p_at(k + 1), tiny));
    const double denom = a - 2.0 * b + c;  // < 0: b is a strict maximum of a and b, >= c
    const double delta = denom < 0.0 ? std::clamp(0.5 * (a - c) / denom, -0.5, 0.5) : 0.0;
    const double frequency_hz = (k + delta) * bin_hz_;
    if (frequency_hz < config_.peaks.min_hz || frequency_hz > config_.peaks.max_hz) continue;
    const double peak_power = std::exp(b - 0.25 * (a - c) * delta);
    const double gain = std::sqrt(peak_power / p);

    SpectralPeak peak;
    peak.bin = k;
    peak.frequency_hz = frequency_hz;
    peak.power = peak_power;
    peak.floor_power = floor;
    peak.snr_db = to_db(peak_power / floor);
    const double before =
        have_lookback ? std::max<double>(past_.front()[static_cast<std::size_t>(k - first_bin_)],
                                         config_.noise_floor.min_power)
                      : floor;  // at the stream's start the floor stands for "before"
    peak.rise_db = to_db(peak_power / before);
    const auto i = static_cast<std::size_t>(k);
    peak.left = std::complex<double>(left[i]) * gain;
    peak.right = std::complex<double>(right[i]) * gain;
    candidates_.push_back(peak);
  }
  const auto max_peaks = static_cast<std::size_t>(config_.peaks.max_peaks);
  if (candidates_.size() > max_peaks) {
    std::nth_element(
        candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(max_peaks),
        candidates_.end(),
        [](const SpectralPeak& x, const SpectralPeak& y) { return x.power > y.power; });
    candidates_.resize(max_peaks);
    std::sort(candidates_.begin(), candidates_.end(),
              [](const SpectralPeak& x, const SpectralPeak& y) {
                return x.frequency_hz < y.frequency_hz;
              });
  }
  out.peaks.assign(candidates_.begin(), candidates_.end());
  out.spectrum_first_bin = first_bin_;
  out.bin_hz = bin_hz_;
  out.sample_rate_hz = static_cast<double>(config_.stft.sample_rate_hz);
  out.above_floor_power.resize(power_.size());
  for (std::size_t i = 0; i < power_.size(); ++i) {
    const double floor = have_floor ? floor_.floor(static_cast<int>(i)) : power_[i];
    out.above_floor_power[i] = static_cast<float>(std::max(0.0, power_[i] - floor));
  }

  floor_.update(power_);
  // Keep the last lookback_frames_ spectra, reusing the oldest buffer.
  if (static_cast<int>(past_.size()) == lookback_frames_) {
    std::vector<float> oldest = std::move(past_.front());
    past_.pop_front();
    oldest = power_;
    past_.push_back(std::move(oldest));
  } else {
    past_.push_back(power_);
  }
}

void nearest_peaks(std::span<const SpectralPeak> peaks, int first_bin, int lobe_bins,
                   std::vector<int>& nearest, std::vector<int>& distance) {
  const int bins = static_cast<int>(nearest.size());
  std::fill(nearest.begin(), nearest.end(), -1);
  distance.assign(nearest.size(), lobe_bins + 1);
  for (std::size_t p = 0; p < peaks.size(); ++p) {
    const int centre = peaks[p].bin - first_bin;
    for (int k = std::max(0, centre - lobe_bins); k <= std::min(bins - 1, centre + lobe_bins);
         ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (std::abs(k - centre) >= distance[i]) continue;
      distance[i] = std::abs(k - centre);
      nearest[i] = static_cast<int>(p);
    }
  }
}

}  // namespace sigtrack::audition

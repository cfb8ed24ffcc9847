#include "sigtrack/audition/multi_f0.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace sigtrack::audition {
namespace {

constexpr int kBands = 30;  // Klapuri 2006, §2.1: c_b for b = 0..29 (up to about 5.5 kHz)

double band_centre_hz(int b) { return 229.0 * (std::pow(10.0, (b + 1) / 21.4) - 1.0); }

}  // namespace

void validate(const SalienceConfig& c) {
  const auto check = [](bool ok, const char* field, const char* what) {
    if (!ok)
      throw std::invalid_argument(std::string("audition harmonics config: harmonics.salience.") +
                                  field + " " + what);
  };
  check(c.alpha_hz >= 0.0, "alpha_hz", "must be >= 0");
  check(c.beta_hz > 0.0, "beta_hz", "must be > 0");
  check(c.whitening_nu >= 0.0 && c.whitening_nu <= 1.0, "whitening_nu", "must be in [0, 1]");
  check(c.cancellation >= 0.0 && c.cancellation <= 1.0, "cancellation", "must be in [0, 1]");
  check(c.polyphony_gamma >= 0.0 && c.polyphony_gamma <= 1.0, "polyphony_gamma",
        "must be in [0, 1]");
  check(c.tau_step_samples > 0.0 && c.tau_step_samples <= 4.0, "tau_step_samples",
        "must be in (0, 4]");
}

MultiF0Estimator::MultiF0Estimator(double f0_min_hz, double f0_max_hz, double max_hz,
                                   const SalienceConfig& config)
    : f0_min_hz_(f0_min_hz), f0_max_hz_(f0_max_hz), max_hz_(max_hz), config_(config) {
  validate(config);
  if (!(f0_min_hz > 0.0 && f0_min_hz < f0_max_hz && f0_max_hz < max_hz)) {
    throw std::invalid_argument(
        "MultiF0Estimator: need 0 < f0_min_hz < f0_max_hz < the band's upper edge");
  }
}

// The triangular bands' bin weights and each bin's place between band centres depend only on
// the spectrum's geometry: made with the tables, once.
void MultiF0Estimator::make_whitening(const BandSpectrum& s) {
  const std::size_t n = s.power.size();
  bands_.clear();
  band_weights_.clear();
  for (int b = 0; b < kBands; ++b) {
    const double lo = band_centre_hz(b - 1) / s.bin_hz - s.first_bin;
    const double c = band_centre_hz(b) / s.bin_hz - s.first_bin;
    const double hi = band_centre_hz(b + 1) / s.bin_hz - s.first_bin;
    if (c < 0.0 || c > static_cast<double>(n - 1)) continue;
    WhiteningBand band;
    band.centre_bin = c;
    band.first_weight = band_weights_.size();
    const auto k_lo = static_cast<std::size_t>(std::max(0.0, std::ceil(lo)));
    const auto k_hi = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, std::floor(hi))));
    for (std::size_t k = k_lo; k <= k_hi; ++k) {
      const double x = static_cast<double>(k);
      const double h = x <= c ? (x - lo) / (c - lo) : (hi - x) / (hi - c);
      if (h <= 0.0) continue;
      band_weights_.push_back({k, h});
      band.weight += h;
    }
    band.end_weight = band_weights_.size();
    if (band.weight <= 0.0) {
      band_weights_.resize(band.first_weight);
      continue;
    }
    bands_.push_back(band);
  }
  bin_band_.assign(n, {0, 0.0});
  if (bands_.empty()) return;
  std::size_t b = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k);
    while (b + 1 < bands_.size() && bands_[b + 1].centre_bin < x) ++b;
    double t = 0.0;  // weight of band b + 1
    if (x > bands_[b].centre_bin && b + 1 < bands_.size()) {
      t = (x - bands_[b].centre_bin) / (bands_[b + 1].centre_bin - bands_[b].centre_bin);
    }
    bin_band_[k] = {b, t};
  }
}

void MultiF0Estimator::whiten(const BandSpectrum& s) {
  const std::size_t n = s.power.size();
  whitened_.assign(n, 0.0F);
  // sigma_b over each triangular band that has bins; gamma_b = sigma_b^(nu - 1).
  gamma_.clear();
  for (const WhiteningBand& band : bands_) {
    double sum = 0.0;
    for (std::size_t i = band.first_weight; i < band.end_weight; ++i) {
      sum += band_weights_[i].h * static_cast<double>(s.power[band_weights_[i].bin]);
    }
    const double sigma = std::sqrt(sum / band.weight);
    gamma_.push_back(sigma > 0.0 ? std::pow(sigma, config_.whitening_nu - 1.0) : 0.0);
  }
  if (gamma_.empty()) return;
  for (std::size_t k = 0; k < n; ++k) {
    const auto [b, t] = bin_band_[k];
    const double g = t > 0.0 ? (1.0 - t) * gamma_[b] + t * gamma_[b + 1] : gamma_[b];
    whitened_[k] = static_cast<float>(g * std::sqrt(std::max(0.0F, s.power[k])));
  }
}

// The bins kappa(tau, m) and weights g(tau, m) of every candidate tau and harmonic m, made once
// per spectrum geometry: they depend only on the sample rate, the bin width and the band.
void MultiF0Estimator::make_tables(std::size_t bins) {
  if (bins > 65535) {
    throw std::invalid_argument("MultiF0Estimator: more than 65535 bins in the band");
  }
  f0s_.clear();
  partials_.clear();
  first_partial_.clear();
  const double fs = sample_rate_hz_;
  const double half = 0.5 * config_.tau_step_samples;
  const auto last = static_cast<long>(bins) - 1;
  for (double tau = fs / f0_max_hz_; tau <= fs / f0_min_hz_; tau += config_.tau_step_samples) {
    const double f0 = fs / tau;
    f0s_.push_back(f0);
    first_partial_.push_back(partials_.size());
    for (int m = 1;; ++m) {
      const double lo_hz = m * fs / (tau + half);
      if (lo_hz > max_hz_) break;
      const double hi_hz = m * fs / (tau - half);
      const long k_lo = std::max(0L, std::lround(lo_hz / bin_hz_) - first_bin_);
      const long k_hi = std::min(last, std::lround(hi_hz / bin_hz_) - first_bin_);
      if (k_lo > k_hi) continue;
      partials_.push_back(
          {static_cast<std::uint16_t>(k_lo), static_cast<std::uint16_t>(k_hi), 0,
           static_cast<float>((f0 + config_.alpha_hz) / (m * f0 + config_.beta_hz))});  // Eq. (4)
    }
  }
  first_partial_.push_back(partials_.size());
  max_width_ = 0;
  for (Partial& p : partials_) {
    max_width_ = std::max<std::size_t>(max_width_, p.k_hi - p.k_lo);
    p.read = static_cast<std::uint32_t>((p.k_hi - p.k_lo) * bins + p.k_lo);
  }
  table_bins_ = bins;
}

// maxima_[w * n + k] = max(residual_[k .. k + w]): each kappa(tau, m) is then one read.
void MultiF0Estimator::make_window_maxima() {
  const std::size_t n = residual_.size();
  maxima_.resize(n * (max_width_ + 1));
  std::copy(residual_.begin(), residual_.end(), maxima_.begin());
  for (std::size_t w = 1; w <= max_width_; ++w) {
    for (std::size_t k = 0; k < n; ++k) {
      const float previous = maxima_[(w - 1) * n + k];
      maxima_[w * n + k] = k + w < n ? std::max(previous, residual_[k + w]) : previous;
    }
  }
}

// Eq. (3), Klapuri 2006: the weighted sum of the largest bin near each harmonic of fs / tau.
float MultiF0Estimator::salience(std::size_t tau_index) const {
  return add_partials(first_partial_[tau_index], first_partial_[tau_index + 1], 0.0F);
}

// s + the weighted window maxima of partials_[from, to), in that order.
float MultiF0Estimator::add_partials(std::size_t from, std::size_t to, float s) const {
  for (std::size_t i = from; i < to; ++i) s += partials_[i].weight * maxima_[partials_[i].read];
  return s;
}

// salience(t) for every tau, four at a time: each tau's sum keeps salience()'s order (the same
// float, to the bit), and four independent sums hide the latency of one long chain of adds.
void MultiF0Estimator::all_saliences(std::vector<float>& out) const {
  const std::size_t n = f0s_.size();
  out.resize(n);
  const Partial* partials = partials_.data();
  const float* maxima = maxima_.data();
  std::size_t t = 0;
  for (; t + 4 <= n; t += 4) {
    const std::size_t* first = &first_partial_[t];
    const std::size_t common = std::min(
        {first[1] - first[0], first[2] - first[1], first[3] - first[2], first[4] - first[3]});
    const Partial* p0 = partials + first[0];
    const Partial* p1 = partials + first[1];
    const Partial* p2 = partials + first[2];
    const Partial* p3 = partials + first[3];
    float s0 = 0.0F;
    float s1 = 0.0F;
    float s2 = 0.0F;
    float s3 = 0.0F;
    for (std::size_t i = 0; i < common; ++i) {
      s0 += p0[i].weight * maxima[p0[i].read];
      s1 += p1[i].weight * maxima[p1[i].read];
      s2 += p2[i].weight * maxima[p2[i].read];
      s3 += p3[i].weight * maxima[p3[i].read];
    }
    out[t] = add_partials(first[0] + common, first[1], s0);
    out[t + 1] = add_partials(first[1] + common, first[2], s1);
    out[t + 2] = add_partials(first[2] + common, first[3], s2);
    out[t + 3] = add_partials(first[3] + common, first[4], s3);
  }
  for (; t < n; ++t) out[t] = salience(t);
}

// leaders_ = the kLeaders taus of the largest first salience, by one insertion pass (most taus
// fall below the last leader at once).
void MultiF0Estimator::first_leaders() {
  leaders_.clear();
  float bar = -1.0F;  // the last leader's salience once there are kLeaders (saliences are >= 0)
  for (std::size_t t = 0; t < first_salience_.size(); ++t) {
    const float s = first_salience_[t];
    if (!(s > bar)) continue;
    if (leaders_.size() == kLeaders) leaders_.pop_back();
    auto at = leaders_.end();
    while (at != leaders_.begin() && first_salience_[*(at - 1)] < s) --at;
    leaders_.insert(at, t);
    if (leaders_.size() == kLeaders) bar = first_salience_[leaders_.back()];
  }
}

std::vector<F0Estimate> MultiF0Estimator::estimate(const BandSpectrum& spectrum, int max_f0s,
                                                   double min_separation) {
  std::vector<F0Estimate> found;
  if (spectrum.power.empty() || !(spectrum.bin_hz > 0.0) || !(spectrum.sample_rate_hz > 0.0))
    return found;
  if (spectrum.sample_rate_hz != sample_rate_hz_ || spectrum.bin_hz != bin_hz_ ||
      spectrum.first_bin != first_bin_ || spectrum.power.size() != table_bins_) {
    sample_rate_hz_ = spectrum.sample_rate_hz;
    bin_hz_ = spectrum.bin_hz;
    first_bin_ = spectrum.first_bin;
    make_tables(spectrum.power.size());
    make_whitening(spectrum);
  }
  whiten(spectrum);
  residual_ = whitened_;
  detected_.assign(whitened_.size(), 0.0F);
  double sum = 0.0;
  double previous_score = 0.0;
  for (int j = 1; j <= max_f0s; ++j) {
    std::size_t best_index = f0s_.size();
    double best = 0.0;
    make_window_maxima();
    const auto excluded = [&](std::size_t t) {
      // a voice's leftover partials: the grouper would drop it as a duplicate
      return std::any_of(found.begin(), found.end(), [&](const F0Estimate& e) {
        return std::abs(f0s_[t] - e.f0_hz) < min_separation * e.f0_hz;
      });
    };
    // The first index of the largest salience wins, as in a plain sweep.
    const auto consider = [&](std::size_t t, double s) {
      if (s > best || (s == best && s > 0.0 && t < best_index)) {
        best = s;
        best_index = t;
      }
    };
    if (exhaustive_) {
      for (std::size_t t = 0; t < f0s_.size(); ++t) {
        if (!excluded(t)) consider(t, static_cast<double>(salience(t)));
      }
    } else if (j == 1) {
      all_saliences(first_salience_);
      for (std::size_t t = 0; t < f0s_.size(); ++t) {
        consider(t, static_cast<double>(first_salience_[t]));
      }
    } else {
      // The residual never exceeds the whitened spectrum and every weight is positive, so no
      // tau's salience exceeds its first sweep's (float sums are monotone too): a tau whose first
      // salience is below the best so far cannot win. The best first saliences are tried first to
      // set that bar; the winner is the plain sweep's, to the bit.
      if (j == 2) first_leaders();
      for (const std::size_t t : leaders_) {
        if (!excluded(t)) consider(t, static_cast<double>(salience(t)));
      }
      for (std::size_t t = 0; t < f0s_.size(); ++t) {
        if (static_cast<double>(first_salience_[t]) < best || excluded(t)) continue;
        consider(t, static_cast<double>(salience(t)));
      }
    }
    if (best_index == f0s_.size() || !(best > 0.0)) break;
    // §2.4: stop when the polyphony score stops growing (gamma 0: only max_f0s stops).
    const double score = (sum + best) / std::pow(static_cast<double>(j), config_.polyphony_gamma);
    if (j > 1 && score <= previous_score) break;
    sum += best;
    previous_score = score;
    found.push_back({f0s_[best_index], best});
    // §2.3: cancel the found voice's partials (their main lobe, +-1 bin where it falls off from
    // the partial's largest bin), weighted by g so that a partial two voices share is not
    // taken whole from the other.
    const auto last = residual_.size() - 1;
    for (std::size_t i = first_partial_[best_index]; i < first_partial_[best_index + 1]; ++i) {
      const Partial& p = partials_[i];
      std::size_t k_best = p.k_lo;
      for (std::size_t k = p.k_lo + 1; k <= p.k_hi; ++k) {
        if (residual_[k] > residual_[k_best]) k_best = k;
      }
      const float peak = residual_[k_best];
      for (std::size_t k = k_best > 0 ? k_best - 1 : 0; k <= std::min(last, k_best + 1); ++k) {
        detected_[k] += p.weight * std::min(residual_[k], peak);
      }
    }
    for (std::size_t k = 0; k < residual_.size(); ++k) {
      residual_[k] =
          std::max(0.0F, whitened_[k] - static_cast<float>(config_.cancellation) * detected_[k]);
    }
  }
  return found;
}

}  // namespace sigtrack::audition

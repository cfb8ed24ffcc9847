#pragma once
// Measurements shared by the binaural renderer's tests (independent of the renderer's code).
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace sigtrack::sim::test {

// Lag D (samples) maximising sum_n l[n] r[n + D]: D > 0 means the right ear lags (left leads).
inline int xcorr_lag(const std::vector<float>& l, const std::vector<float>& r, int max_lag) {
  int best = 0;
  double best_value = -1e300;
  const auto n = static_cast<long>(std::min(l.size(), r.size()));
  for (int d = -max_lag; d <= max_lag; ++d) {
    double s = 0.0;
    for (long i = std::max(0L, -static_cast<long>(d)); i < n && i + d < n; ++i) {
      s += static_cast<double>(l[static_cast<std::size_t>(i)]) * r[static_cast<std::size_t>(i + d)];
    }
    if (s > best_value) {
      best_value = s;
      best = d;
    }
  }
  return best;
}

// Fractional lag (same sign as xcorr_lag) of the cross-correlation restricted to a band:
// maximises Re sum_k conj(L_k) R_k e^{j w_k tau} over bins in [f_lo, f_hi].
inline double band_xcorr_lag(const std::vector<float>& l, const std::vector<float>& r, double fs,
                             double f_lo, double f_hi, double max_lag, double step = 0.02) {
  constexpr std::size_t kN = 4096;
  std::vector<std::complex<double>> cross;
  std::vector<double> omega;
  for (std::size_t k = 0; k <= kN / 2; ++k) {
    const double f = fs * static_cast<double>(k) / kN;
    if (f < f_lo || f > f_hi) continue;
    const double w = 2.0 * std::numbers::pi * static_cast<double>(k) / kN;
    std::complex<double> lk, rk;
    for (std::size_t n = 0; n < l.size(); ++n)
      lk += static_cast<double>(l[n]) * std::polar(1.0, -w * n);
    for (std::size_t n = 0; n < r.size(); ++n)
      rk += static_cast<double>(r[n]) * std::polar(1.0, -w * n);
    cross.push_back(std::conj(lk) * rk);
    omega.push_back(w);
  }
  double best = 0.0;
  double best_value = -1e300;
  for (double tau = -max_lag; tau <= max_lag; tau += step) {
    double s = 0.0;
    for (std::size_t i = 0; i < cross.size(); ++i)
      s += (cross[i] * std::polar(1.0, omega[i] * tau)).real();
    if (s > best_value) {
      best_value = s;
      best = tau;
    }
  }
  return best;
}

inline std::vector<float> white_noise(std::size_t n, std::uint64_t seed, float rms = 0.1F) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g(0.0F, rms);
  std::vector<float> x(n);
  for (auto& v : x) v = g(rng);
  return x;
}

inline double energy(const std::vector<float>& x) {
  double s = 0.0;
  for (float v : x) s += static_cast<double>(v) * v;
  return s;
}

}  // namespace sigtrack::sim::test

#pragma once
// Ground truth for the front end on recorded speech, computed from the CLEAN mono signal by
// methods independent of the front end: each STFT frame's energy (speech or pause) and its pitch
// by normalised autocorrelation (the textbook method, at 8 kHz: the recordings' own rate).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace sigtrack::audition::test {

struct ReferenceFrame {
  double energy = 0.0;       // mean square of the frame's samples
  double f0_hz = 0.0;        // autocorrelation pitch, 0 when not periodic enough
  double periodicity = 0.0;  // the normalised autocorrelation at that lag, in [-1, 1]
};

// Frames of `frame_size` samples every `hop` samples of a 48 kHz mono signal (as the STFT makes
// them: frame m starts at m * hop).
inline std::vector<ReferenceFrame> reference_frames(const std::vector<float>& x, int frame_size,
                                                    int hop, double f0_min_hz = 80.0,
                                                    double f0_max_hz = 400.0) {
  constexpr int kDecimation = 6;  // 48 kHz -> 8 kHz by 6-sample means (the source is 8 kHz)
  constexpr double kRate = 8000.0;
  std::vector<double> y(x.size() / kDecimation);
  for (std::size_t i = 0; i < y.size(); ++i) {
    double s = 0.0;
    for (int j = 0; j < kDecimation; ++j) s += x[i * kDecimation + static_cast<std::size_t>(j)];
    y[i] = s / kDecimation;
  }
  const int min_lag = static_cast<int>(std::floor(kRate / f0_max_hz));
  const int max_lag = static_cast<int>(std::ceil(kRate / f0_min_hz));
  const int n = frame_size / kDecimation;
  std::vector<ReferenceFrame> out;
  for (std::size_t start = 0; start + static_cast<std::size_t>(frame_size) <= x.size();
       start += static_cast<std::size_t>(hop)) {
    ReferenceFrame f;
    double e = 0.0;
    for (std::size_t i = start; i < start + static_cast<std::size_t>(frame_size); ++i) {
      e += static_cast<double>(x[i]) * x[i];
    }
    f.energy = e / frame_size;
    const std::size_t b = start / kDecimation;
    std::vector<double> nac(static_cast<std::size_t>(max_lag + 2), 0.0);
    for (int lag = min_lag - 1; lag <= max_lag + 1; ++lag) {
      double xy = 0.0;
      double xx = 0.0;
      double yy = 0.0;
      for (int i = 0; i + lag < n; ++i) {
        const double a = y[b + static_cast<std::size_t>(i)];
        const double c = y[b + static_cast<std::size_t>(i + lag)];
        xy += a * c;
        xx += a * a;
        yy += c * c;
      }
      nac[static_cast<std::size_t>(lag)] = xx > 0.0 && yy > 0.0 ? xy / std::sqrt(xx * yy) : 0.0;
    }
    double best = -1.0;
    for (int lag = min_lag; lag <= max_lag; ++lag)
      best = std::max(best, nac[static_cast<std::size_t>(lag)]);
    // The shortest lag whose local maximum is within 10 % of the best: the period, not a multiple.
    for (int lag = min_lag; lag <= max_lag; ++lag) {
      const auto l = static_cast<std::size_t>(lag);
      if (nac[l] >= nac[l - 1] && nac[l] >= nac[l + 1] && nac[l] >= 0.9 * best) {
        const double a = nac[l - 1];
        const double c = nac[l + 1];
        const double denom = a - 2.0 * nac[l] + c;
        const double delta = denom < 0.0 ? 0.5 * (a - c) / denom : 0.0;
        f.f0_hz = kRate / (lag + delta);
        f.periodicity = nac[l];
        break;
      }
    }
    out.push_back(f);
  }
  return out;
}

// A high percentile of the frames' energies: "loud speech" for relative thresholds.
inline double energy_percentile(const std::vector<ReferenceFrame>& frames, double q) {
  std::vector<double> e;
  for (const ReferenceFrame& f : frames) e.push_back(f.energy);
  if (e.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(e.size() - 1));
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(k), e.end());
  return e[k];
}

}  // namespace sigtrack::audition::test

#pragma once
// Synthetic binaural test signals for the Audition front end's tests (spectrum and harmonics):
// harmonic complexes with known partials and an exact interaural delay, and white noise.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace sigtrack::audition::test {

struct Stereo {
  std::vector<double> left;
  std::vector<double> right;
  explicit Stereo(std::size_t n = 0) : left(n, 0.0), right(n, 0.0) {}
  std::size_t size() const { return left.size(); }

  std::vector<float> interleaved() const {
    std::vector<float> out(2 * left.size());
    for (std::size_t i = 0; i < left.size(); ++i) {
      out[2 * i] = static_cast<float>(left[i]);
      out[2 * i + 1] = static_cast<float>(right[i]);
    }
    return out;
  }
};

struct Partial {
  double frequency_hz = 0.0;
  double amplitude = 0.0;
  double phase_rad = 0.0;  // at t = 0 in the left ear
};

// The harmonics 1..count of f0_hz, amplitude `amplitude` each, phases 0.7 n^2 rad (known and
// not all aligned, so the complex is not one big pulse).
inline std::vector<Partial> harmonic_partials(double f0_hz, int count, double amplitude) {
  std::vector<Partial> p;
  for (int n = 1; n <= count; ++n) {
    p.push_back({n * f0_hz, amplitude, 0.7 * n * n});
  }
  return p;
}

// Adds the partials over samples [begin, end): left(t) = sum a cos(2 pi f t + phi); the right
// ear hears it tau_s later, right(t) = left(t - tau_s) (tau_s > 0: a source on the left). The
// delay is exact (each partial is evaluated at t - tau). `gain(t)` scales both ears.
template <class Gain>
void add_partials(Stereo& s, const std::vector<Partial>& partials, double tau_s, int rate_hz,
                  std::size_t begin, std::size_t end, Gain gain) {
  for (std::size_t i = begin; i < end && i < s.size(); ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const double g = gain(t);
    double l = 0.0;
    double r = 0.0;
    for (const Partial& p : partials) {
      const double w = 2.0 * std::numbers::pi * p.frequency_hz;
      l += p.amplitude * std::cos(w * t + p.phase_rad);
      r += p.amplitude * std::cos(w * (t - tau_s) + p.phase_rad);
    }
    s.left[i] += g * l;
    s.right[i] += g * r;
  }
}
inline void add_partials(Stereo& s, const std::vector<Partial>& partials, double tau_s, int rate_hz,
                         std::size_t begin, std::size_t end) {
  add_partials(s, partials, tau_s, rate_hz, begin, end, [](double) { return 1.0; });
}

// Independent white Gaussian noise of standard deviation sigma in each ear over [begin, end).
inline void add_white_noise(Stereo& s, double sigma, std::uint32_t seed, std::size_t begin = 0,
                            std::size_t end = static_cast<std::size_t>(-1)) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  for (std::size_t i = begin; i < end && i < s.size(); ++i) {
    s.left[i] += normal(rng);
    s.right[i] += normal(rng);
  }
}

// The wrapped difference a - b in (-pi, pi].
inline double wrapped(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

// For periodic Hann of length N and the STFT's scaling (2 / sum w, sum w = N / 2), white noise of
// variance sigma^2 in one ear gives E|X[k]|^2 = sigma^2 (2 / sum w)^2 sum w^2
// = sigma^2 (16 / N^2)(3 N / 8) = 6 sigma^2 / N; the ears' mean power has the same mean.
inline double hann_white_noise_power(double sigma, int frame_size) {
  return 6.0 * sigma * sigma / frame_size;
}

}  // namespace sigtrack::audition::test

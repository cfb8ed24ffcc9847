#pragma once
// Several F0s at once from the spectrum itself (issue 4, step 3, "several groups at once"):
// Klapuri, "Multiple fundamental frequency estimation by summing harmonic amplitudes", ISMIR 2006
// (the "direct" method), as the source of the harmonic grouper's F0 candidates.
//
// Why: a comb of 0.06 F0 windows on a frame's peak list finds a peak in most of its slots by chance
// when two voices in a room give ~80 peaks over 90-3000 Hz, so the greedy grouper's second voice is
// often a chance comb at 3/2 or 4/3 of the first (audition/README.md, "two talkers"). Summing the
// whitened spectrum's harmonic amplitudes with a weight falling with the partial's frequency, and
// cancelling each found voice's partials before looking for the next, does not count chance peaks
// as evidence: a weak upper slot adds little, a missing low harmonic costs much.
//
// 1. Whitening (Klapuri 2006, §2.1): the magnitude spectrum's standard deviation sigma_b in
//    30 triangular bands of centres c_b = 229 (10^((b+1)/21.4) - 1) Hz; each bin is scaled by
//    gamma(k) = sigma^(nu - 1), interpolated between the centres (nu = 0.33).
// 2. Salience (Eq. (3)): s(tau) = sum_m g(tau, m) max_{k in kappa(tau, m)} Y(k), kappa the bins
//    between m fs / (tau + dtau / 2) and m fs / (tau - dtau / 2), dtau = 0.5 samples, and
//    g(tau, m) = (fs / tau + alpha) / (m fs / tau + beta) (Eq. (4); alpha 27 Hz, beta 320 Hz for
//    93 ms frames; ours are 85 ms).
// 3. Iterative estimation and cancellation (§2.3): the best tau of the residual is a voice; its
//    partials' weighted amplitudes g Y_R(k_m), spread by the window's main lobe, add to the
//    detected spectrum Y_D, and the residual becomes max(0, Y - d Y_D) (d = 0.89).
// 4. Polyphony (§2.4): the search stops when S(j) = sum_{i<=j} s_i / j^gamma stops growing
//    (gamma = 0.70), or at max_f0s.
//
// The input is the frame's power above the room's floor (PeakFrame::above_floor_power), so that a
// stationary hum or fan does not make a voice.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sigtrack::audition {

struct SalienceConfig {
  double alpha_hz = 27.0;         // Klapuri 2006, Eq. (4), 93 ms frames
  double beta_hz = 320.0;         // likewise
  double whitening_nu = 0.33;     // §2.1
  double cancellation = 0.89;     // d, §2.3
  double polyphony_gamma = 0.70;  // §2.4
  double tau_step_samples = 0.5;  // dtau, §2.2
};

struct F0Estimate {
  double f0_hz = 0.0;
  double salience = 0.0;  // s(tau) on the residual it was found in
  int source = -1;        // the direction (PeakSources) whose part of the spectrum it came from
};

// The spectrum a frame's F0s are estimated on: power per bin from `first_bin`.
struct BandSpectrum {
  std::span<const float> power;
  int first_bin = 0;
  double bin_hz = 0.0;
  double sample_rate_hz = 0.0;
};

class MultiF0Estimator {
 public:
  // F0s in [f0_min_hz, f0_max_hz]; partials up to max_hz. Throws std::invalid_argument for a bad
  // config.
  MultiF0Estimator(double f0_min_hz, double f0_max_hz, double max_hz, const SalienceConfig& config);

  // Up to max_f0s F0s, in the order found (most salient first), each at least min_separation
  // (relative) from those found before it.
  std::vector<F0Estimate> estimate(const BandSpectrum& spectrum, int max_f0s,
                                   double min_separation = 0.0);

  // Every sweep over every tau, one at a time: the plain search that the bounded sweeps
  // (estimate's default) must equal to the bit. For tests and measurements.
  void set_exhaustive_sweeps(bool on) { exhaustive_ = on; }

 private:
  struct Partial {           // 12 bytes: the sweep reads ~20 000 of them per voice and frame
    std::uint16_t k_lo = 0;  // kappa(tau, m), bins from the spectrum's first
    std::uint16_t k_hi = 0;
    std::uint32_t read = 0;  // maxima_[read] = the largest residual bin in kappa
    float weight = 0.0F;     // g(tau, m)
  };
  void make_whitening(const BandSpectrum& spectrum);
  void whiten(const BandSpectrum& spectrum);
  void make_tables(std::size_t bins);
  void make_window_maxima();
  float salience(std::size_t tau_index) const;
  float add_partials(std::size_t from, std::size_t to, float s) const;
  void all_saliences(std::vector<float>& out) const;

  bool exhaustive_ = false;
  double f0_min_hz_;
  double f0_max_hz_;
  double max_hz_;
  SalienceConfig config_;
  double sample_rate_hz_ = 0.0;
  double bin_hz_ = 0.0;
  int first_bin_ = 0;
  std::size_t table_bins_ = 0;
  std::vector<double> f0s_;                 // fs / tau, per tau of the grid
  std::vector<std::size_t> first_partial_;  // per tau, into partials_ (one more at the end)
  std::vector<Partial> partials_;
  std::size_t max_width_ = 0;  // the widest kappa, in bins - 1
  std::vector<float> maxima_;
  struct WhiteningBand {  // §2.1's triangular band b, with its bins' weights in band_weights_
    double centre_bin = 0.0;
    double weight = 0.0;  // the sum of its bins' weights
    std::size_t first_weight = 0;
    std::size_t end_weight = 0;
  };
  struct BinWeight {
    std::size_t bin = 0;
    double h = 0.0;
  };
  struct BinBand {  // a bin's gamma: (1 - t) gamma_b + t gamma_{b+1}
    std::size_t band = 0;
    double t = 0.0;
  };
  std::vector<WhiteningBand> bands_;
  std::vector<BinWeight> band_weights_;
  std::vector<BinBand> bin_band_;
  std::vector<double> gamma_;
  std::vector<float> whitened_;
  std::vector<float> residual_;
  std::vector<float> detected_;
  void first_leaders();
  static constexpr std::size_t kLeaders = 8;  // first-sweep leaders, tried first after the first F0
  std::vector<float> first_salience_;         // per tau, from the first F0's sweep: an upper bound
  std::vector<std::size_t> leaders_;
};

void validate(const SalienceConfig& config);

}  // namespace sigtrack::audition

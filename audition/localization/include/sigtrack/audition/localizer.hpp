#pragma once
// Direction of a harmonic group from its interaural evidence (paper 1 §4.1, paper 2 §3.1), and
// the GCC-PHAT baseline on the same bins. Pure functions of their inputs: no files, no clocks.
//
// The paper's localizer, for azimuth hypotheses theta (every 5 deg in +-90):
//   Eq. (1)  d(theta) = 1/n sum_{f < 1.5 kHz} (P_h(theta, f) - P_s(f))^2 / f, the difference
//            wrapped to [-pi, pi), P_s = arg of the bin's summed cross-spectrum, P_h the head
//            model's IPD;
//   Eq. (2)  BF_IPD(theta) = 1 - Phi((d(theta) - m) / sqrt(s / n)), m and s the mean and
//            variance of d over the hypotheses, n their number;
//   Table 1  BF_IID(theta) from the sign of I = sum_{1.5..3 kHz} IID(f);
//   Eq. (3)  BF = BF_IPD BF_IID + (1 - BF_IPD) BF_IID + BF_IPD (1 - BF_IID);
// and the n best directions with BF as their reliability.

#include <memory>
#include <span>
#include <vector>

#include "sigtrack/audition/evidence.hpp"
#include "sigtrack/audition/interaural_model.hpp"
#include "sigtrack/audition/localization_config.hpp"

namespace sigtrack::audition {

// ---- The paper's equations, one function each --------------------------------------------------

// Eq. (1) for each azimuth. Uses the bins with 0 < f < ipd_max_hz and a non-zero cross-spectrum;
// `used` (if given) receives their number. All distances are 0 when no bin qualifies.
std::vector<double> ipd_distances(std::span<const InterauralBin> bins, const InterauralModel& model,
                                  std::span<const double> azimuths_deg, double ipd_max_hz,
                                  IpdWeighting weighting, int* used = nullptr);

// Eq. (2). `belief` = 1 - Phi(z) and `doubt` = Phi(z) = 1 - belief, computed separately so that
// the doubt of a hypothesis whose belief rounds to 1 keeps its order. When the distances do not
// vary (no IPD evidence) every belief is 0.5: nothing is known.
struct IpdBelief {
  std::vector<double> belief;
  std::vector<double> doubt;
};
IpdBelief ipd_belief(std::span<const double> distances, IpdBeliefSpread spread);

// I = sum of 10 log10(P_L / P_R) over the bins with min_hz <= f <= max_hz; `used` gets their
// number.
double iid_sum_db(std::span<const InterauralBin> bins, double min_hz, double max_hz,
                  int* used = nullptr);

// Table 1, DESIGN.md's sign convention: with I >= 0 (left ear louder; the paper: "decided as
// left") the hypotheses left of the centre band get belief_louder_side, those right of it
// belief_quieter_side, and the reverse for I < 0; |theta| <= centre_half_width_deg gets
// belief_centre. Without any IID bin (have_iid false) every hypothesis gets belief_centre: ours,
// the paper would call an empty sum "left".
std::vector<double> iid_belief(std::span<const double> azimuths_deg, double iid_sum_db,
                               bool have_iid, const IidBeliefConfig& config);

// Eq. (3): Dempster-Shafer combination of two beliefs in the same hypothesis, which equals
// 1 - (1 - a)(1 - b).
constexpr double dempster_shafer(double a, double b) {
  return a * b + (1.0 - a) * b + a * (1.0 - b);
}

// ---- Localizers ---------------------------------------------------------------------------------

struct LocalizationResult {
  std::vector<DirectionBelief> n_best;  // best first, at most n_best_directions
  int ipd_bins = 0;  // bins that entered Eq. (1) (paper) or the steered response (GCC-PHAT)
  int iid_bins = 0;  // bins in the IID sum
  double iid_sum_db = 0.0;
};

class Localizer {
 public:
  virtual ~Localizer() = default;
  // Bins are a harmonic group's peaks (HarmonicEvidence::harmonics) or, for GCC-PHAT, any set of
  // STFT bins; each bin's cross-spectrum may be a sum over frames (its phase is then the
  // energy-weighted mean phase: evidence integrated over time).
  virtual LocalizationResult localize(std::span<const InterauralBin> bins) const = 0;
  LocalizationResult localize(const HarmonicEvidence& evidence) const {
    return localize(evidence.harmonics);
  }
  virtual const std::vector<double>& azimuths_deg() const = 0;
};

// Everything Eqs. (1)-(3) computed, per hypothesis (for tests, logs and the viewer).
struct PaperScores {
  std::vector<double> azimuths_deg;
  std::vector<double> distance;  // Eq. (1)
  std::vector<double> bf_ipd;    // Eq. (2)
  std::vector<double> bf_iid;    // Table 1
  std::vector<double> combined;  // Eq. (3)
  // (1 - BF_IPD)(1 - BF_IID) = 1 - combined, without rounding: the ranking key.
  std::vector<double> doubt;
  int ipd_bins = 0;
  int iid_bins = 0;
  double iid_sum_db = 0.0;
};

class PaperLocalizer final : public Localizer {
 public:
  PaperLocalizer(const LocalizationConfig& config, std::shared_ptr<const InterauralModel> model);
  PaperScores score(std::span<const InterauralBin> bins) const;
  // Ranked by Eq. (3). Where the sqrt(s / n) of Eq. (2) saturates several beliefs at 1, the
  // ranking uses the unrounded doubt (same order as Eq. (3)), and exact ties go to the smaller
  // d(theta), then to the smaller |theta|.
  LocalizationResult localize(std::span<const InterauralBin> bins) const override;
  using Localizer::localize;
  const std::vector<double>& azimuths_deg() const override { return azimuths_; }

 private:
  LocalizationConfig config_;
  std::shared_ptr<const InterauralModel> model_;
  std::vector<double> azimuths_;
};

// GCC-PHAT steered over the same hypotheses with the same head model (ours: the baseline the
// issue asks for): score(theta) = 1/N sum_f Re(C(f) / |C(f)| e^(-j IPD_model(theta, f))) over
// the N bins with gcc_phat_min_hz <= f <= gcc_phat_max_hz, in [-1, 1]. The n-best list carries
// max(0, score) as its reliability.
class GccPhatLocalizer final : public Localizer {
 public:
  GccPhatLocalizer(const LocalizationConfig& config, std::shared_ptr<const InterauralModel> model);
  // The normalised steered response per hypothesis; `used` gets N.
  std::vector<double> steered_response(std::span<const InterauralBin> bins,
                                       int* used = nullptr) const;
  LocalizationResult localize(std::span<const InterauralBin> bins) const override;
  using Localizer::localize;
  const std::vector<double>& azimuths_deg() const override { return azimuths_; }

  // The model's phase at fixed frequencies (an STFT's bins), as cos and sin per hypothesis, made
  // once: the response over bins at those frequencies is then a sum of products, no trigonometry.
  struct FixedBins {
    std::vector<double> frequencies_hz;
    std::vector<double> cos_ipd, sin_ipd;  // frequency-major, azimuths_deg().size() per row
  };
  FixedBins fixed_bins(std::vector<double> frequencies_hz) const;
  // steered_response(bins) for bins at table.frequencies_hz, in that order (bins.size() equal);
  // a bin without cross-spectrum counts as absent.
  std::vector<double> steered_response(const FixedBins& table,
                                       std::span<const InterauralBin> bins) const;

 private:
  LocalizationConfig config_;
  std::shared_ptr<const InterauralModel> model_;
  std::vector<double> azimuths_;
};

// The harmonic steered response (ours, method harmonic_srp): per harmonic group, each harmonic's
// cross-spectrum C_h summed over the group's F0 track, phase-transformed and steered against the
// head model's interaural phase:
//   score(theta) = sum_h w_h cos(arg C_h - IPD_model(theta, f_h)) / sum_h w_h,
// over the harmonics with min_hz <= f_h <= max_hz, in [-1, 1]. w_h = gamma_h^k with the
// interaural coherence gamma_h = |C_h| / sqrt(P_L,h P_R,h) of the summed frames: the direct
// sound keeps the interaural phase steady from frame to frame (gamma near 1), reverberation and
// a second voice make it wander (gamma falls), so the harmonics the direct sound dominates
// count most; no 1/f weight (Eq. (1)'s favours the low harmonics, which tell directions apart
// least). The cosine needs no unwrapping, so the harmonics above the IPD limit count as well.
// The n-best list carries max(0, score) as its reliability.
class HarmonicSrpLocalizer final : public Localizer {
 public:
  HarmonicSrpLocalizer(const LocalizationConfig& config,
                       std::shared_ptr<const InterauralModel> model);
  std::vector<double> steered_response(std::span<const InterauralBin> bins,
                                       int* used = nullptr) const;
  LocalizationResult localize(std::span<const InterauralBin> bins) const override;
  // Ranked on (this response + weight x other_response) / (1 + weight), other_response being
  // another steered response over the same azimuths (harmonic_srp.full_band_weight: GCC-PHAT's
  // over the full band); weight 0 or a response of another size: localize(bins).
  LocalizationResult localize_mixed(std::span<const InterauralBin> bins,
                                    std::span<const double> other_response, double weight) const;
  using Localizer::localize;
  const std::vector<double>& azimuths_deg() const override { return azimuths_; }

 private:
  LocalizationConfig config_;
  std::shared_ptr<const InterauralModel> model_;
  std::vector<double> azimuths_;
};

// The interaural coherence |C| / sqrt(P_L P_R) of a bin summed over frames, in [0, 1]; 0 without
// power.
double interaural_coherence(const InterauralBin& bin);

// The localizer config.method names, on `model` (make_interaural_model(config) if null).
std::unique_ptr<Localizer> make_localizer(const LocalizationConfig& config,
                                          std::shared_ptr<const InterauralModel> model = nullptr);

// ---- Integrating evidence over time ------------------------------------------------------------

// Adds one frame's bin into a running sum: cross-spectra and powers add (so the phase of the sum
// weights each frame by its energy), the frequency is the power-weighted mean.
void accumulate(InterauralBin& sum, const InterauralBin& frame);

// One harmonic group's frames (its F0 track) summed harmonic by harmonic: the bin of harmonic n
// = round(f / f0) of every frame goes into harmonic n's sum. F0 is the mean of the frames'.
HarmonicEvidence accumulate_harmonics(std::span<const HarmonicEvidence> frames);

}  // namespace sigtrack::audition

#include "sigtrack/audition/harmonics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace sigtrack::audition {
namespace {

// Candidates closer than this (relative) are one candidate: their collections would coincide.
constexpr double kSameCandidate = 0.002;
// Candidates refined by least squares per group search: the best after one collection. The
// refinement only moves F0 by a fraction of the tolerance, so the winner is among them.
constexpr std::size_t kRefined = 8;
// Least-squares refinement passes (each collects again with the refined F0).
constexpr int kRefinePasses = 2;

struct Collection {
  double f0_hz = 0.0;
  int count = 0;
  int missing = 0;
  double power = 0.0;
  double score = 0.0;
  bool valid = false;
};

class Grouper {
 public:
  Grouper(std::span<const SpectralPeak> peaks, const GroupingConfig& config,
          std::span<const int> peak_source)
      : peaks_(peaks),
        peak_source_(peak_source),
        config_(config),
        free_(peaks.size(), true),
        slot_(static_cast<std::size_t>(config.max_harmonic_number) + 1, -1),
        slot_distance_(slot_.size(), 0.0),
        masked_(slot_.size(), false) {}

  // F0s from a multi-F0 estimator, in its order: each collects its free peaks (refined by least
  // squares) and must pass the tests a peak comb does.
  std::vector<HarmonicGroup> run_estimates(std::span<const F0Estimate> estimates) {
    std::vector<HarmonicGroup> groups;
    for (const F0Estimate& e : estimates) {
      if (static_cast<int>(groups.size()) >= config_.max_groups) break;
      source_ = peak_source_.empty() ? -1 : e.source;
      const Collection best = refine(e.f0_hz);
      if (!best.valid) continue;
      if (duplicate_of(groups, best.f0_hz)) continue;
      groups.push_back(take(best));
    }
    source_ = -1;
    return groups;
  }

  std::vector<HarmonicGroup> run(std::span<const double> prior_f0_hz,
                                 std::vector<HarmonicGroup> groups = {}) {
    priors_ = prior_f0_hz;
    std::vector<Collection> found;
    // Each pass takes one comb's peaks; dropped duplicates also take a pass (bounded).
    for (int pass = 0;
         pass < 2 * config_.max_groups && static_cast<int>(groups.size()) < config_.max_groups;
         ++pass) {
      make_candidates(prior_f0_hz);
      found.clear();
      for (const double f0 : candidates_) {
        Collection c = evaluate(f0);
        if (c.valid) found.push_back(c);
      }
      if (found.empty()) break;
      const std::size_t keep = std::min(kRefined, found.size());
      std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(keep),
                        found.end(), better);
      Collection best;
      for (std::size_t i = 0; i < keep; ++i) {
        const Collection c = refine(found[i].f0_hz);
        if (c.valid && (!best.valid || better(c, best))) best = c;
      }
      if (!best.valid) break;
      const bool duplicate = duplicate_of(groups, best.f0_hz);
      HarmonicGroup group = take(best);  // a duplicate's peaks are taken too, and dropped
      if (!duplicate) groups.push_back(std::move(group));
    }
    return groups;
  }

 private:
  // Within min_f0_separation of a group found before: that voice's glide, not another voice.
  // Two directions may each hold a voice of one F0: only a group of the same source (or of
  // none) is a duplicate.
  bool duplicate_of(const std::vector<HarmonicGroup>& groups, double f0_hz) const {
    return std::any_of(groups.begin(), groups.end(), [&](const HarmonicGroup& g) {
      const bool same_source = source_ < 0 || g.source < 0 || g.source == source_;
      return same_source && std::abs(f0_hz - g.f0_hz) < config_.min_f0_separation * g.f0_hz;
    });
  }

  // Whether peak j may join a group of the current source.
  bool of_source(std::size_t j) const {
    return source_ < 0 || peak_source_[j] < 0 || peak_source_[j] == source_;
  }

  static bool better(const Collection& a, const Collection& b) {
    if (a.score != b.score) return a.score > b.score;
    return a.power > b.power;
  }

  void make_candidates(std::span<const double> prior_f0_hz) {
    candidates_.clear();
    for (std::size_t i = 0; i < peaks_.size(); ++i) {
      if (!free_[i]) continue;
      for (int m = 1; m <= config_.max_subharmonic; ++m) {
        const double f0 = peaks_[i].frequency_hz / m;
        if (f0 >= config_.f0_min_hz && f0 <= config_.f0_max_hz) candidates_.push_back(f0);
      }
    }
    for (const double f0 : prior_f0_hz) {
      if (f0 >= config_.f0_min_hz && f0 <= config_.f0_max_hz) candidates_.push_back(f0);
    }
    std::sort(candidates_.begin(), candidates_.end());
    std::size_t out = 0;
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      if (out > 0 && candidates_[i] <= candidates_[out - 1] * (1.0 + kSameCandidate)) continue;
      candidates_[out++] = candidates_[i];
    }
    candidates_.resize(out);
  }

  // Fills slot_ with the nearest free peak per harmonic number of f0; returns the count. With
  // masked_slots_not_missing, masked_[n] says a peak an earlier group took lies within the
  // tolerance of harmonic n: that harmonic may be there, hidden under the other voice's partial.
  int fill_slots(double f0) {
    std::fill(slot_.begin(), slot_.end(), -1);
    std::fill(masked_.begin(), masked_.end(), false);
    const double tol = config_.harmonicity_tolerance;
    const int max_n = config_.max_harmonic_number;
    int count = 0;
    // Peaks ascend: those below (1 - tol) F0 are nearest to no harmonic n >= 1 within tol.
    const double lowest_hz = (1.0 - tol) * f0;
    const auto first = std::partition_point(
        peaks_.begin(), peaks_.end(),
        [lowest_hz](const SpectralPeak& p) { return p.frequency_hz < lowest_hz; });
    // Harmonic n's window, (n -+ tol) F0, widened by far more than rounding: a peak outside
    // every window is within tol of no harmonic, and needs no division (most peaks are). A peak
    // inside window n is nearest to harmonic n (tol < 0.5): its distance is |f / F0 - n|.
    constexpr double kSlack = 1e-9;
    int window = 1;
    double window_lo_hz = (1.0 - tol) * f0 * (1.0 - kSlack);
    double window_hi_hz = (1.0 + tol) * f0 * (1.0 + kSlack);
    for (auto j = static_cast<std::size_t>(first - peaks_.begin()); j < peaks_.size(); ++j) {
      const double f_hz = peaks_[j].frequency_hz;
      while (f_hz > window_hi_hz && window <= max_n) {
        ++window;
        window_lo_hz = (window - tol) * f0 * (1.0 - kSlack);
        window_hi_hz = (window + tol) * f0 * (1.0 + kSlack);
      }
      if (window > max_n) break;  // peaks ascend: every later one is above max_n's window too
      if (f_hz < window_lo_hz) continue;
      const double distance = std::abs(f_hz / f0 - window);
      if (distance > tol) continue;
      const auto n = static_cast<std::size_t>(window);
      if (!of_source(j)) {
        masked_[n] = true;  // another direction's partial: this voice's may be under it
        continue;
      }
      if (!free_[j]) {
        masked_[n] = config_.masked_slots_not_missing;
        continue;
      }
      if (slot_[n] < 0) {
        ++count;
      } else if (distance >= slot_distance_[n]) {
        continue;
      }
      slot_[n] = static_cast<int>(j);
      slot_distance_[n] = distance;
    }
    return count;
  }

  Collection evaluate(double f0) {
    Collection c;
    c.f0_hz = f0;
    c.count = fill_slots(f0);
    if (c.count < config_.min_harmonics) return c;
    if (f0 < config_.f0_min_hz || f0 > config_.f0_max_hz) return c;
    int highest = 0;
    int lowest_found = 0;
    for (std::size_t n = 1; n < slot_.size(); ++n) {
      if (slot_[n] >= 0) {
        highest = static_cast<int>(n);
        if (lowest_found == 0) lowest_found = highest;
        c.power += peaks_[static_cast<std::size_t>(slot_[n])].power;
      }
    }
    if (lowest_found > config_.max_lowest_harmonic) return c;
    // Slots from the lowest one in the band to the highest found that hold no peak.
    const int lowest = std::max(1, static_cast<int>(std::ceil(config_.band_min_hz / f0)));
    for (int n = lowest; n < highest; ++n) {
      const auto k = static_cast<std::size_t>(n);
      if (slot_[k] < 0 && !masked_[k]) ++c.missing;
    }
    c.score = c.count - config_.missing_harmonic_penalty * c.missing;
    if (c.score < config_.min_score) return c;
    for (const double prior : priors_) {
      if (std::abs(f0 - prior) <= config_.prior_tolerance * prior) {
        c.score += config_.prior_bonus;
        break;
      }
    }
    c.valid = true;
    return c;
  }

  // Least squares over the collected peaks, f_n = n F0: F0 = sum n f_n / sum n^2.
  double fitted_f0() const {
    double num = 0.0;
    double den = 0.0;
    for (std::size_t n = 1; n < slot_.size(); ++n) {
      if (slot_[n] < 0) continue;
      const double dn = static_cast<double>(n);
      num += dn * peaks_[static_cast<std::size_t>(slot_[n])].frequency_hz;
      den += dn * dn;
    }
    return den > 0.0 ? num / den : 0.0;
  }

  Collection refine(double f0) {
    Collection c = evaluate(f0);
    for (int pass = 0; pass < kRefinePasses && c.count >= config_.min_harmonics; ++pass) {
      const double fitted = fitted_f0();
      if (std::abs(fitted - c.f0_hz) <= 1e-9 * c.f0_hz) break;
      c = evaluate(fitted);
    }
    return c;
  }

  HarmonicGroup take(const Collection& c) {
    evaluate(c.f0_hz);  // slot_ for the winner
    HarmonicGroup group;
    group.f0_hz = c.f0_hz;
    group.score = c.score;
    group.source = source_;
    double before = 0.0;
    for (std::size_t n = 1; n < slot_.size(); ++n) {
      if (slot_[n] < 0) continue;
      const auto j = static_cast<std::size_t>(slot_[n]);
      free_[j] = false;
      const SpectralPeak& p = peaks_[j];
      group.harmonics.push_back({static_cast<int>(n), p});
      group.power += p.power;
      group.floor_power += p.floor_power;
      before += p.power * std::pow(10.0, -p.rise_db / 10.0);
    }
    group.snr_db = 10.0 * std::log10(group.power / group.floor_power);
    group.rise_db = 10.0 * std::log10(group.power / before);
    return group;
  }

  std::span<const SpectralPeak> peaks_;
  std::span<const int> peak_source_;  // empty, or per peak
  int source_ = -1;                   // of the estimate being collected; -1 = any peak
  std::span<const double> priors_;
  const GroupingConfig& config_;
  std::vector<bool> free_;
  std::vector<int> slot_;  // per harmonic number: index of the peak, -1 for none
  std::vector<double> slot_distance_;
  std::vector<bool> masked_;  // per harmonic number: an earlier group's peak fits it
  std::vector<double> candidates_;
};

}  // namespace

NearestHarmonic nearest_harmonic(double ratio) {
  // Peak-to-F0 ratios are positive: truncating ratio + 0.5 is std::round there, without the
  // libm call that was a tenth of the grouping's time (candidates x peaks per frame).
  const double n = ratio >= 0.0 && ratio < 1e9 ? static_cast<double>(static_cast<long>(ratio + 0.5))
                                               : std::round(ratio);
  return {static_cast<int>(n), std::abs(ratio - n)};
}

std::vector<HarmonicGroup> group_harmonics(std::span<const SpectralPeak> peaks,
                                           const GroupingConfig& config,
                                           std::span<const double> prior_f0_hz,
                                           std::span<const F0Estimate> estimates,
                                           std::span<const int> peak_source) {
  if (!(config.harmonicity_tolerance > 0.0 && config.harmonicity_tolerance < 0.5) ||
      !(config.f0_min_hz > 0.0 && config.f0_min_hz < config.f0_max_hz) ||
      config.min_harmonics < 1 || config.max_harmonic_number < 1 || config.max_subharmonic < 1 ||
      config.max_groups < 0) {
    throw std::invalid_argument("group_harmonics: bad GroupingConfig (see validate())");
  }
  if (!peak_source.empty() && peak_source.size() != peaks.size()) {
    throw std::invalid_argument("group_harmonics: one peak source per peak, or none");
  }
  Grouper grouper(peaks, config, peak_source);
  if (config.f0_candidates == F0Candidates::kSalience) {
    // The estimator's voices first; then the greedy comb search on the peaks they left, as
    // with kPeaks (a voice the estimator's polyphony test stopped before).
    return grouper.run(prior_f0_hz, grouper.run_estimates(estimates));
  }
  return grouper.run(prior_f0_hz);
}

}  // namespace sigtrack::audition

#pragma once
// Harmonic grouping (issue 4, step 3; paper 1 §4.1, paper 2 §3.1: "extracted peaks are clustered
// according to harmonicity. A frequency of F_n is grouped as an overtone (integer multiple) of F_0
// if the relation |F_n/F_0 - floor(F_n/F_0)| <= 0.06 holds").
//
// The papers print floor(): taken literally it accepts only overtones at or just ABOVE a multiple
// (2.95 F0 gives 0.95 and is rejected, 3.05 F0 gives 0.05 and is accepted). An integer multiple
// is meant, so we measure the distance to the NEAREST integer, |F_n/F_0 - round(F_n/F_0)|.
//
// Several groups at once (two people talking together): candidates F0 are the free peaks divided
// by 1..max_subharmonic (and any prior F0s, e.g. the tracks' last ones) within [f0_min, f0_max];
// each candidate collects, per harmonic number, the nearest free peak within the tolerance, its
// F0 is refined by least squares (F0 = sum n f_n / sum n^2) and the peaks collected again; it
// scores (harmonics found) - penalty * (slots missing), plus prior_bonus near a prior F0; a slot
// with no free peak but a peak an earlier group took within the tolerance is masked by that
// voice, not missing (masked_slots_not_missing, off by default: crossing combs of two voices). The
// best candidate that has min_harmonics peaks, a score (without the bonus) of min_score and a
// lowest harmonic <= max_lowest_harmonic becomes a group and takes its peaks (each peak belongs
// to at most one group); one within min_f0_separation of an earlier group's F0 is a duplicate
// of that voice (its upper harmonics smeared by a glide within the window): its peaks are taken
// and it is dropped. Repeat up to max_groups.

#include <span>
#include <vector>

#include "sigtrack/audition/harmonics_config.hpp"
#include "sigtrack/audition/peaks.hpp"

namespace sigtrack::audition {

// The harmonic number nearest to `ratio` = F_n / F0 and the distance to it, |ratio - n|.
struct NearestHarmonic {
  int number = 0;
  double distance = 0.0;
};
NearestHarmonic nearest_harmonic(double ratio);

struct GroupedPeak {
  int harmonic_number = 0;  // n: the peak is the n-th harmonic of the group's F0
  SpectralPeak peak;
};

struct HarmonicGroup {
  double f0_hz = 0.0;                  // least-squares fit to the group's peaks
  std::vector<GroupedPeak> harmonics;  // ascending harmonic number, one peak per number
  double power = 0.0;                  // sum of the peaks' power
  double floor_power = 0.0;            // sum of the floor under them
  double snr_db = 0.0;                 // 10 log10(power / floor_power)
  double rise_db = 0.0;                // 10 log10(power / the same bins' power before)
  double score = 0.0;                  // the grouping score it won with
  int source = -1;                     // its estimate's direction (PeakSources), -1 for none
};

// Where each peak of a frame comes from (the pipeline's direction clusters,
// audition/localization/direction_clusters.hpp), when two or more directions are heard: the
// estimator runs on each direction's part of the spectrum, and an F0 found there collects only
// that direction's peaks and the undecided ones.
struct PeakSources {
  std::vector<int> of_peak;         // per peak: a direction index, or -1 undecided
  std::vector<double> azimuth_deg;  // per direction
  std::size_t count() const { return azimuth_deg.size(); }
};

// Groups one frame's peaks (ascending frequency, as PeakDetector gives them). `prior_f0_hz`
// are extra candidates. Groups come out in the order they were found (best first). With
// config.f0_candidates == kSalience the candidates are `estimates` instead (a MultiF0Estimator's
// on the same frame), tried in their order, and the priors are not used. `peak_source` (empty,
// or one per peak: PeakSources::of_peak): an estimate with a source collects only that source's
// peaks and the undecided (-1) ones, and is a duplicate only of an earlier group of its source.
std::vector<HarmonicGroup> group_harmonics(std::span<const SpectralPeak> peaks,
                                           const GroupingConfig& config,
                                           std::span<const double> prior_f0_hz = {},
                                           std::span<const F0Estimate> estimates = {},
                                           std::span<const int> peak_source = {});

}  // namespace sigtrack::audition

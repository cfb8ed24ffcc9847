#pragma once
// Settings of the localizer (paper 1 §4.1, paper 2 §3.1) with the papers' defaults, read from
// the `audition` section of config/sound.yaml. Every number the localizer uses comes from here.

#include <filesystem>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {

// Which localizer scores the hypotheses.
enum class LocalizationMethod {
  kPaper,        // Eqs. (1)-(3) and Table 1: IPD distance, IID side, Dempster-Shafer
  kGccPhat,      // ours: the well-known baseline, a steered response of the phase-transformed
                 // cross-spectrum with the same head model
  kHarmonicSrp,  // ours: a steered response of each harmonic group's own phase-transformed
                 // cross-spectra (its harmonics only), weighted by interaural coherence
};

// How the harmonic steered response weights each harmonic.
enum class SrpWeighting {
  kCoherence,  // ours: |sum C| / sqrt(sum P_L sum P_R) over the track, low where reverberation
               // (or another voice) smears the harmonic's interaural phase
  kEqual,      // every harmonic alike (the plain phase transform)
};

// The harmonic steered response (method harmonic_srp).
struct HarmonicSrpConfig {
  double min_hz = 90.0;    // ours: the paper's peak band, as for GCC-PHAT
  double max_hz = 3000.0;  // the cosine needs no unwrapping: harmonics above 1.5 kHz count too
  SrpWeighting weighting = SrpWeighting::kCoherence;
  // The weight is coherence^exponent: 1 = proportional; larger trusts the clean harmonics more.
  double coherence_exponent = 2.0;
  // The evidence: comb = the STFT bins at every multiple of the group's F0 in the band (the
  // strongest within +-comb_search_bins of n F0, for the F0's error at high n), summed over the
  // F0 track; peaks = only the harmonics the peak picker found (HarmonicEvidence).
  bool comb = true;
  int comb_search_bins = 1;
  // Each harmonic's cross-spectrum sums its bin and the +-comb_lobe_bins around it (comb only):
  // a steady partial has one interaural phase across its window's main lobe (Hann: +-2 bins), so
  // the lobe's bins add its energy against the noise and the room, not another direction.
  int comb_lobe_bins = 2;
  // In a frame where two or more directions are heard (DirectionClustersConfig), a comb slot
  // whose bins (its lobe) hold a spectral peak that is not this group's harmonic n (another
  // group's, another direction's, or one off n F0 by more than the harmonicity tolerance) is
  // left out of that frame: the peak is another voice's partial, and steers the group there.
  // Not in other frames: on one talker, skipping slots left a few harmonics that point anywhere.
  bool comb_skip_foreign_peaks = false;
  // Steer the head model's interaural level as well as its phase (the two-ear steering vector
  // a = (10^(IID/40) e^(j IPD/2), 10^(-IID/40) e^(-j IPD/2)) against each harmonic's 2 x 2
  // spectral matrix), or the phase only (the phase transform).
  bool interaural_level = true;
  // Precedence (comb evidence): each frame's harmonic counts with weight
  // max(onset_floor, 1 - P(onset_lookback_ms ago) / P(now)) at its bin: a rising harmonic
  // carries the direct sound, a steady or decaying one mostly the room's. onset_floor 1 = off.
  double onset_lookback_ms = 90.0;
  double onset_floor = 1.0;
  // Ours: each group's steered response is (comb + w x full band) / (1 + w), the full band being
  // the phase-transformed cross-spectrum of every bin in gcc_phat.min_hz..max_hz summed over the
  // evidence window (GCC-PHAT's evidence on the same head model); from frames where two or more
  // directions are heard, only the bins of the peaks heard from the group's. In a reverberant
  // room a steady partial keeps a stable but wrong interaural phase (the direct sound and the
  // walls' reflections add up to it) that its coherence weight cannot see; over the whole band
  // those errors differ from bin to bin and average out, while the comb keeps each group on its
  // own voice. Not while the body turns (the motor's noise is in every bin). 0 = the comb alone.
  double full_band_weight = 0.0;
};

// Where the predicted interaural phase (and level) of each hypothesis comes from.
enum class HeadModelKind {
  kEpipolar,     // the papers' auditory epipolar geometry: path difference r(theta + sin theta)
  kFreeField,    // two microphones in free field: path difference d sin theta
  kSphere,       // exact scattering of a wave by a rigid sphere (Duda & Martens 1998)
  kSofa,         // measured head-related transfer functions from a SOFA file
  kCalibration,  // a table written by a calibration tool (calibration_file.hpp)
};

// The denominator of the z value in Eq. (2).
enum class IpdBeliefSpread {
  kStandardError,      // paper: sqrt(s / n); many hypotheses saturate at belief 1
  kStandardDeviation,  // ours: sqrt(s), a graded belief
};

// How the harmonics are averaged in Eq. (1).
enum class IpdWeighting {
  kEqual,           // paper: 1 / n over the harmonics below the IPD limit
  kCrossMagnitude,  // ours: each harmonic weighted by |sum of X_L conj(X_R)|, its energy
};

// Azimuth hypotheses: "every 5 degree discrete value in the range of +-90 degree".
struct AzimuthGridConfig {
  double min_deg = -90.0;
  double max_deg = 90.0;
  double step_deg = 5.0;
  // min, min + step, ..., max.
  std::vector<double> azimuths_deg() const;
};

// Table 1 in DESIGN.md's sign convention: positive I = the left ear is louder.
struct IidBeliefConfig {
  double min_hz = 1500.0;  // paper 2 (paper 1: 1200)
  double max_hz = 3000.0;
  double centre_half_width_deg = 30.0;
  double belief_centre = 0.5;
  double belief_louder_side = 0.65;
  double belief_quieter_side = 0.35;
};

struct HeadModelConfig {
  HeadModelKind kind = HeadModelKind::kEpipolar;
  double radius_m = 0.09;  // DATA.md: KEMAR's measured delays fit r = 9 cm in r(theta+sin theta)
  double speed_of_sound_m_s = 343.0;
  double microphone_distance_m = 0.18;  // free field: two ears 2 r apart
  // Rigid sphere: 0 = plane wave (far source), else a point source at this distance.
  double sphere_source_distance_m = 0.0;
  double sphere_frequency_step_hz = 10.0;
  // SOFA: file, elevation of the horizontal plane used, FFT length of the HRIRs, and the rate
  // libmysofa resamples them to (the audio rate).
  std::filesystem::path sofa_path = "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa";
  double sofa_elevation_deg = 0.0;
  int sofa_fft_size = 4096;
  int sample_rate_hz = 48000;
  std::filesystem::path calibration_path;  // required when kind == kCalibration
};

// Direction clusters (ours, audition/localization/direction_clusters.hpp): the directions a
// frame's spectral peaks come from, each peak steered on its own, so that two voices talking at
// once are grouped apart.
struct DirectionClustersConfig {
  bool enabled = false;
  double time_constant_ms = 240.0;   // the memory of the peaks' votes
  double min_separation_deg = 20.0;  // two directions closer than this are one
  double min_share = 0.3;            // another direction needs this share of the first's votes
  double margin = 0.2;               // a peak's steered power there over at the next direction
  int max_directions = 3;
  // Only peaks below this vote (all are labelled): above it a partial's interaural phase fits
  // several directions, and one talker's votes made a second, steady direction (measured).
  double vote_max_hz = 1500.0;
  // A peak votes only if some direction's steered power reaches this (1 = the head model's
  // interaural phase and level exactly): a partial of one plane wave comes close, a bin two
  // voices or the room share rarely does. Measured 0.8-0.95: below 0.95 a talker alone made a
  // second direction often enough for a false source in the turning scene.
  double vote_min_power = 0.95;
};

struct LocalizationConfig {
  LocalizationMethod method = LocalizationMethod::kPaper;
  AzimuthGridConfig azimuth;
  double ipd_max_hz = 1500.0;  // paper 2; paper 1: 1200
  IidBeliefConfig iid;
  int n_best_directions = 20;
  IpdBeliefSpread ipd_belief_spread = IpdBeliefSpread::kStandardError;
  IpdWeighting ipd_weighting = IpdWeighting::kEqual;
  double gcc_phat_min_hz = 90.0;  // ours: the band the paper's peaks come from
  double gcc_phat_max_hz = 3000.0;
  HarmonicSrpConfig harmonic_srp;
  DirectionClustersConfig direction_clusters;
  HeadModelConfig head;

  // The highest frequency any part of the localizer asks a head model about.
  double max_frequency_hz() const;
};

// Reads audition.{sample_rate_hz, azimuth, ipd, iid, n_best_directions, localization} from the
// `audition` section; absent keys keep the defaults above. Throws config::ConfigError (file,
// line, key) for a value out of range or inconsistent with another. Unknown keys are reported by
// the document's check_all_keys_used(), as for every section.
LocalizationConfig load_localization_config(const config::Section& audition);

}  // namespace sigtrack::audition

#pragma once
// The tunables of harmonic grouping, F0 tracking, the voiced-speech gate and separation
// (issue 4, Processing 3-4). Defaults: the papers' where they give one, ours (with the reason)
// otherwise. load_harmonics_config() reads them from the `audition` section of config/sound.yaml.

#include "sigtrack/audition/multi_f0.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {

// Where a frame's F0 candidates come from. kPeaks: every free peak divided by 1..max_subharmonic,
// the best comb taken greedily (harmonics.hpp). kSalience: the F0s a multi-F0 estimator finds
// on the frame's spectrum (multi_f0.hpp, Klapuri 2006), in its order; each still collects its
// peaks and must pass the same tests as a peak comb.
enum class F0Candidates { kPeaks, kSalience };

struct GroupingConfig {
  F0Candidates f0_candidates = F0Candidates::kPeaks;
  SalienceConfig salience;  // kSalience only
  // Both papers: F_n is an overtone of F0 within 0.06, "determined by trial and error"
  // (audition.harmonicity_tolerance), measured to the NEAREST integer (see harmonics.hpp).
  double harmonicity_tolerance = 0.06;
  // Ours: the F0 range of speech (adult men from about 80 Hz, children up to about 400 Hz).
  double f0_min_hz = 80.0;
  double f0_max_hz = 400.0;
  // Ours: a group needs 3 harmonics (2 peaks fit some F0 always; the voiced gate does the rest).
  int min_harmonics = 3;
  // Ours: harmonic numbers above this are not grouped (3 kHz / 80 Hz = 37).
  int max_harmonic_number = 40;
  // Ours: F0 candidates are each peak divided by 1..3 (a weak or filtered fundamental). With a
  // second voice a voice's low harmonics are often a few Hz off its comb (pulled by the other's
  // partial in the same 11.7 Hz main lobe), so a candidate from them misses its upper harmonics
  // (1 % off is a 0.06 miss at harmonic 6); 1..6 finds those combs (two talkers both reported at
  // SNR 10 dB 17.5 -> 28.7 % with min_track_frames 2) but adds false sources in the 4-channel
  // motor-noise scenes (test_motor_noise.cpp), so 3 stays.
  int max_subharmonic = 3;
  // Ours: a candidate scores (harmonics found) - penalty * (harmonic slots missing between the
  // band's lowest and its highest found): F0/2 finds the same peaks but misses every other slot.
  double missing_harmonic_penalty = 0.5;
  // Ours: when true, a slot that holds no free peak but a peak an earlier group of the frame
  // took (within the tolerance) is not "missing": two voices talking together hide each other's
  // partials where their combs cross, and a second voice need not pay for the first one's peaks.
  // Off: on the two-talker scenes it changes little (both reported 30.0 / 17.5 / 32.5 / 21.2 %
  // against 30.0 / 17.5 / 33.8 / 20.0 %) and it moves the paper method's error in the 4-channel
  // motor-noise scenes past its guard (10.7 deg against 10.2 allowed).
  bool masked_slots_not_missing = false;
  // Ours: a candidate within prior_tolerance (relative) of a prior F0 (a live track's) scores
  // prior_bonus more: a voice keeps its F0 rather than flip an octave on one weak frame.
  double prior_bonus = 1.0;
  double prior_tolerance = 0.15;
  // Ours: what a group must be besides min_harmonics peaks. Its score without the prior bonus
  // is at least min_score (sparse fits like harmonics {3, 5, 8, 9} of some F0 are what an
  // 85 ms window makes of the leftovers of a gliding voice), its lowest harmonic is at most
  // max_lowest_harmonic (a voice's first harmonics are its strongest), and its F0 is at least
  // min_f0_separation (relative) from the F0s of the frame's groups found before it (a voice
  // gliding within the window splits its upper harmonics into a second, near-identical
  // comb; two talkers closer than that are not separable at 11.7 Hz resolution anyway). A
  // candidate that fails the last test is dropped together with its peaks.
  double min_score = 2.0;
  int max_lowest_harmonic = 3;
  double min_f0_separation = 0.15;
  // Ours: at most this many groups (talkers) per frame.
  int max_groups = 4;
  // Ours: where the frame's peaks come from two or more directions (HarmonicTracker::process
  // with PeakSources), the estimator looks for at most this many F0s in each direction's part
  // of the spectrum: one talker, two where a direction holds two (measured alike with more; each
  // costs a sweep).
  int max_f0s_per_direction = 2;
  // The band's lower edge (audition.peaks.min_hz): slots below it are not "missing".
  double band_min_hz = 90.0;
  // Its upper edge (audition.peaks.max_hz): the multi-F0 estimator sums partials up to it.
  double band_max_hz = 3000.0;
};

struct TrackingConfig {
  // Ours: a group continues a track when its F0 is within 15 % of the track's last F0 (a fast
  // glide of speech, 240 to 220 Hz in two 30 ms cycles, stays one track; an octave is 100 %).
  double continuity_tolerance = 0.15;
  // Ours: a track survives this many frames without a group (a weak frame mid-vowel).
  int max_gap_frames = 2;
  // Ours: the interaural evidence sums the track's frames of the last 240 ms (8 cycles of 30 ms):
  // long enough to average reverberant phase noise, short enough for a walking talker.
  double evidence_window_ms = 240.0;
};

// "reject groups that are not voiced speech (three random peaks fit some F0 within 0.06: gate on
// onset, SNR and continuity)" (issue 4). A track is voiced when all three hold.
struct VoicingConfig {
  // Continuity (ours): at least 3 frames with a group (90 ms at 30 ms cycles; a syllable's
  // voiced part is longer, a chance fit of noise peaks rarely lasts 3 frames). 2 frames reports
  // both of two talkers far more often (30 -> 41 % with max_subharmonic 6, the voice talking
  // over another loses its group every few frames) and silence, noise and hum still give no
  // false event, but the motor-noise scenes get more false sources (test_motor_noise.cpp).
  int min_track_frames = 3;
  // SNR (ours): the evidence window's harmonic power over the floor under it, at least 12 dB.
  double min_snr_db = 12.0;
  // Onset (ours): speech starts with a rise; the track's largest group rise over its first
  // onset_frames frames (power over the same bins peaks.onset_lookback_ms earlier) >= 3 dB.
  double onset_min_rise_db = 3.0;
  int onset_frames = 3;
  // Hold-back (ours): a track's frames before it passes the gate are kept, and when it passes,
  // those no older than this are emitted too, each stamped with its own frame's capture time.
  // Without it the first min_track_frames - 1 frames of every voiced run (60 ms at 30 ms cycles)
  // never give an event. Bounded because such an event reaches the association late: 100 ms
  // (3 frames at 30 ms cycles) stays well inside its 200 ms delay window (paper 2 3.5), so it
  // still lands in capture order there. 0 = the frames before the gate are dropped.
  double hold_back_ms = 100.0;
};

struct SeparationConfig {
  // Ours: each harmonic keeps its peak bin +-2 bins (a Hann main lobe), so the inverse FFT of a
  // group's peaks holds > 99 % of each partial's energy.
  int half_width_bins = 2;
};

struct HarmonicsConfig {
  GroupingConfig grouping;
  TrackingConfig tracking;
  VoicingConfig voicing;
  SeparationConfig separation;
};

// Throws std::invalid_argument naming the field.
void validate(const HarmonicsConfig& config);

// Reads `audition`: harmonicity_tolerance, peaks.min_hz, harmonics.{f0_min_hz, f0_max_hz,
// min_harmonics, max_harmonic_number, max_subharmonic, missing_harmonic_penalty,
// masked_slots_not_missing, prior_bonus, prior_tolerance, min_score, max_lowest_harmonic,
// min_f0_separation, max_groups, max_f0s_per_direction},
// tracks.{continuity_tolerance, max_gap_frames, evidence_window_ms}, voicing.{min_track_frames,
// min_snr_db, onset_min_rise_db, onset_frames, hold_back_ms}, separation.{half_width_bins}. Absent
// keys keep the defaults. Throws config::ConfigError at the offending key.
HarmonicsConfig load_harmonics_config(const config::Section& audition);

}  // namespace sigtrack::audition

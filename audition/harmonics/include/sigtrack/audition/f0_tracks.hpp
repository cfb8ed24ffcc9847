#pragma once
// F0 tracks: harmonic groups followed over frames, with the interaural evidence the localizer
// scores (issue 4: "score directions on each harmonic group's cross-spectrum accumulated over its
// recent frames (its F0 track), not on one frame's phase, and reject groups that are not voiced
// speech ... gate on onset, SNR and continuity").
//
// Each frame: the peaks are grouped (the live tracks' last F0s are extra candidates), each group
// continues the live track of nearest F0 within continuity_tolerance (greedy, nearest pair
// first), the others start tracks. A track missing for more than max_gap_frames ends. Ids are
// 1, 2, 3, ... in order of onset and never reused by one HarmonicTracker.
//
// The evidence of a track is, per harmonic number n, the InterauralBin summed over the track's
// frames of the last evidence_window_ms (the last round(window / frame period) frames by frame
// index, this one included; counted in frames, so time-stamp rounding cannot add one): cross = sum
// X_L conj(X_R), power_left/right = sum |X|^2, frequency_hz = the power-weighted mean of the peaks'
// frequencies, frames = how many were summed.

#include <cstdint>
#include <optional>
#include <vector>

#include "sigtrack/audition/evidence.hpp"
#include "sigtrack/audition/harmonics.hpp"
#include "sigtrack/audition/harmonics_config.hpp"
#include "sigtrack/audition/multi_f0.hpp"
#include "sigtrack/audition/peaks.hpp"
#include "sigtrack/clock/clock.hpp"

namespace sigtrack::audition {

// One track's state after one frame in which it had a group.
struct F0TrackUpdate {
  std::uint64_t track_id = 0;
  clock::Nanos onset_time_ns = 0;    // capture time of the track's first frame
  clock::Nanos capture_time_ns = 0;  // of this frame (its first sample; see StftFrame)
  clock::Nanos centre_time_ns = 0;   // of this frame's centre sample
  std::uint64_t frame_index = 0;
  std::uint64_t first_sample_index = 0;
  int frames = 0;                     // frames with a group since the onset
  double snr_db = 0.0;                // harmonic power over the floor, over the evidence window
  double onset_rise_db = 0.0;         // largest group rise over the first onset_frames frames
  bool voiced = false;                // passed the voiced-speech gate (VoicingConfig)
  HarmonicGroup group;                // this frame's group
  HarmonicEvidence evidence;          // f0_hz = this frame's; one bin per harmonic number seen
  std::vector<int> harmonic_numbers;  // of evidence.harmonics, same order (ascending)
};

class HarmonicTracker {
 public:
  // frame_period_s: the STFT's hop (Stft::frame_period_s()). Throws std::invalid_argument for a
  // bad config (validate()) or period.
  HarmonicTracker(const HarmonicsConfig& config, double frame_period_s);

  // Groups one frame's peaks and updates the tracks; returns one update per track that had a
  // group in this frame (voiced or not), in the order of their groups. With `sources` of two or
  // more directions (one per peak of `frame`), the estimator runs on each direction's part of
  // the spectrum (the bins of the other directions' peaks left out), most salient F0 first, and
  // each F0 collects its direction's peaks (group_harmonics). Tracks still continue by F0 alone:
  // a direction cluster's label is one frame's, and tying tracks to it broke them (measured).
  std::vector<F0TrackUpdate> process(const PeakFrame& frame, const PeakSources* sources = nullptr);

  // The live tracks' ids (including those in a gap).
  std::vector<std::uint64_t> live_track_ids() const;
  const HarmonicsConfig& config() const { return config_; }

 private:
  struct Observation {
    std::uint64_t frame_index;
    std::vector<GroupedPeak> harmonics;
    double power;
    double floor_power;
  };
  struct Track {
    std::uint64_t id;
    clock::Nanos onset_time_ns;
    double last_f0_hz;
    int frames;
    int missed;
    double onset_rise_db;
    std::vector<Observation> window;  // oldest first
  };

  F0TrackUpdate update_track(Track& track, const HarmonicGroup& group, const PeakFrame& frame);

  HarmonicsConfig config_;
  std::vector<F0Estimate> estimate_by_source(const PeakFrame& frame, const PeakSources& sources,
                                             int voices_possible);

  std::optional<MultiF0Estimator> estimator_;  // f0_candidates: salience
  std::vector<float> masked_power_;            // a source's part of the spectrum
  std::vector<int> nearest_peak_;              // per bin of the band: a peak's index, or -1
  std::vector<int> nearest_distance_;          // per bin of the band: bins to that peak
  std::uint64_t window_frames_;
  std::vector<Track> tracks_;
  std::uint64_t next_id_ = 1;
};

}  // namespace sigtrack::audition

#pragma once
// Direction clusters (ours): the directions the spectral peaks of recent frames come from, and
// which of them each peak of this frame belongs to.
//
// Two people talking at once put ~80 peaks in a frame; a comb of one voice's F0 finds peaks of
// the other voice in many of its slots by chance, and those steer the group to the other talker
// (audition/README.md, "Accuracy"). Where the voices stand apart, each peak's own interaural
// phase and level already tell most of them apart (measured on the two-talker scenes with each
// voice's render alone: 83-91 % of the strong peaks lie nearer their own talker's interaural
// cross-spectrum than the other's). So each peak is steered on its own. A peak below
// vote_max_hz whose best steered power (the harmonic steered response's, one bin) reaches
// vote_min_power votes for the directions within kVoteSpread of its best; the votes decay with
// time_constant_ms; the directions are the largest vote sums at least min_separation_deg apart
// with at least min_share of the first's votes; and every peak belongs to the direction where
// its steered power beats every other direction's by `margin` (else to none: a low partial,
// whose phase hardly changes with azimuth, or one between two talkers).

#include <memory>
#include <span>
#include <vector>

#include "sigtrack/audition/evidence.hpp"
#include "sigtrack/audition/interaural_model.hpp"
#include "sigtrack/audition/localization_config.hpp"

namespace sigtrack::audition {

class DirectionClusters {
 public:
  // frame_period_s: the STFT's hop. Throws std::invalid_argument for a null model, an empty
  // grid or a bad config.
  DirectionClusters(const DirectionClustersConfig& config,
                    std::shared_ptr<const InterauralModel> model, std::vector<double> azimuths_deg,
                    double frame_period_s);

  // One frame: one bin per spectral peak (its own X_L conj X_R and powers). Votes, updates the
  // directions and writes each peak's direction index (into directions_deg()) or -1 to
  // `direction_of_peak` (resized to peaks.size()). With fewer than two directions, or within one
  // time constant of the start or a reset(), every peak is -1.
  void update(std::span<const InterauralBin> peaks, std::vector<int>& direction_of_peak);

  // Forgets the votes and directions (the body turned: they were heard in another frame).
  void reset();

  // The directions after the last update, most votes first; within one time constant of a
  // start or reset() at most one.
  const std::vector<double>& directions_deg() const { return directions_deg_; }

 private:
  DirectionClustersConfig config_;
  std::shared_ptr<const InterauralModel> model_;
  std::vector<double> azimuths_deg_;
  double decay_;                      // per frame
  long warm_up_frames_ = 0;           // one time constant
  long frames_ = 0;                   // updates since the start or the last reset()
  std::vector<double> votes_;         // per azimuth
  std::vector<int> direction_index_;  // per direction: its azimuth's index
  std::vector<double> directions_deg_;
  std::vector<double> score_;  // peaks x azimuths, this frame
  // Scratch of update(), kept so that a frame allocates nothing.
  std::vector<double> smooth_;        // per azimuth
  std::vector<bool> excluded_;        // per azimuth
  std::vector<double> at_direction_;  // per direction
  std::vector<double> ipd_, iid_;
};

}  // namespace sigtrack::audition

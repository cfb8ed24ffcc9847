#pragma once
// The adaptive noise floor "automatically determined by the stable auditory conditions of the
// room" (paper 1 §4.1, paper 2 §3.1). The papers do not say how; we use a documented simple
// tracker instead of Martin (2001)'s full minimum statistics, per bin k of a power spectrum P:
//
//   P < F * update_below:  F <- F + beta (P - F)        recursive mean of noise-like frames
//                                                       (Hirsch and Ehrlicher 1995)
//   otherwise:             F <- F * rise                (rise_db_per_s: a louder room is learned)
//   always:                F <- min(F, cap * M)         M = minimum over min_window_ms of the
//                                                       lightly smoothed power S (Martin's
//                                                       sub-window minimum search)
//
// Why this: it estimates the MEAN noise power without a bias factor (a minimum-statistics
// floor needs one that depends on the noise's distribution: a bin of the mean of two ears is
// exponential when the ears' noise is coherent and Gamma(2) when it is independent); the only
// bias is the truncation at update_below (5x the mean: 0.3 % low for Gamma(2), 3 % = 0.14 dB low
// for exponential power, net of the rise). But while people talk without a pause the bins
// between their gliding partials hold sidelobes and sweeps within update_below of the floor
// most of the time, so the mean of "noise-like" frames creeps up towards the speech (Hirsch's
// known overestimate in long speech): 11-12 dB over the room after 2 s of two voices. The cap
// holds it: the minimum M over 1.5 s still sees the room in the gaps, and the floor stays within
// cap_above_min_db (6 dB) of it. On steady noise M (S smoothed over ~3 frames, ~Gamma(4)) lies
// 3-6 dB below the mean, so the cap clips a few bins in a hundred there: the mean floor is at
// most ~0.4 dB low. The cap also lets a floor that started on loud speech fall to within 6 dB of
// the noise as soon as S has (about 0.5 s after 30 dB of speech).
// beta = 1 - exp(-hop / time_constant). The first 1/beta frames are a plain running mean (the
// floor's warm-up), so it does not start from one frame's random power.
//
// What it cannot know: a stationary partial present from the first frame, or one that grows by
// less than about update_below_db per time constant, is "the room" and is learned into the floor
// (as a fan's hum should be).

#include <cstdint>
#include <span>
#include <vector>

#include "sigtrack/audition/spectrum_config.hpp"

namespace sigtrack::audition {

class NoiseFloor {
 public:
  // Tracks `bins` values updated once per frame of period frame_period_s.
  NoiseFloor(const NoiseFloorConfig& config, int bins, double frame_period_s);

  // Learns one frame's power (bins values). The first frame initialises the floor to it.
  void update(std::span<const float> power);

  // The current floor (power), one per bin; min_power before the first update.
  std::span<const double> floor() const { return floor_; }
  double floor(int bin) const { return floor_[static_cast<std::size_t>(bin)]; }
  std::uint64_t frames() const { return frames_; }

 private:
  NoiseFloorConfig config_;
  double beta_;
  double smooth_;        // weight of the old value in S
  double rise_;          // per frame
  double update_below_;  // linear
  double cap_;           // linear
  int sub_window_frames_;
  int sub_windows_;
  std::vector<double> floor_;
  std::vector<double> smoothed_;     // S
  std::vector<double> current_min_;  // minimum of S in the current sub-window
  std::vector<double> stored_min_;   // minimum of S over the finished sub-windows (a ring)
  std::vector<double> window_min_;   // minimum over stored_min_
  int sub_window_fill_ = 0;
  int next_stored_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace sigtrack::audition

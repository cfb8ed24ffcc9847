#include "sigtrack/audition/direction_clusters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "interaural_util.hpp"

namespace sigtrack::audition {
namespace {

// A peak's vote goes to every direction whose steered power is within this of its best: the
// phase of a low partial hardly changes with azimuth, so it votes for a wide arc, thinly.
constexpr double kVoteSpread = 0.05;

}  // namespace

DirectionClusters::DirectionClusters(const DirectionClustersConfig& config,
                                     std::shared_ptr<const InterauralModel> model,
                                     std::vector<double> azimuths_deg, double frame_period_s)
    : config_(config),
      model_(std::move(model)),
      azimuths_deg_(std::move(azimuths_deg)),
      decay_(0.0),
      votes_(azimuths_deg_.size(), 0.0),
      ipd_(azimuths_deg_.size()),
      iid_(azimuths_deg_.size()) {
  if (!model_) throw std::invalid_argument("DirectionClusters: no head model");
  if (azimuths_deg_.empty()) throw std::invalid_argument("DirectionClusters: no azimuths");
  if (!(frame_period_s > 0.0) || !(config.time_constant_ms > 0.0) || config.max_directions < 1) {
    throw std::invalid_argument("DirectionClusters: bad frame period or config");
  }
  decay_ = std::exp(-1000.0 * frame_period_s / config.time_constant_ms);
  warm_up_frames_ =
      static_cast<long>(std::ceil(config.time_constant_ms / (1000.0 * frame_period_s)));
}

void DirectionClusters::reset() {
  std::fill(votes_.begin(), votes_.end(), 0.0);
  frames_ = 0;
  direction_index_.clear();
  directions_deg_.clear();
}

void DirectionClusters::update(std::span<const InterauralBin> peaks,
                               std::vector<int>& direction_of_peak) {
  const std::size_t na = azimuths_deg_.size();
  // A full row of steered power for each voting peak (below vote_max_hz); the others are
  // steered at the directions only, once those are known.
  score_.assign(peaks.size() * na, 0.0);
  for (double& v : votes_) v *= decay_;
  ++frames_;
  for (std::size_t p = 0; p < peaks.size(); ++p) {
    const InterauralBin& b = peaks[p];
    const double cross = std::abs(b.cross);
    if (!(cross > 0.0) || b.frequency_hz > config_.vote_max_hz) continue;
    double* s = &score_[p * na];
    model_->at_frequency(b.frequency_hz, azimuths_deg_, ipd_, iid_);
    const double phase = std::arg(b.cross);
    double best = -2.0;
    for (std::size_t i = 0; i < na; ++i) {
      s[i] = steered_power(b.power_left, b.power_right, cross, phase, ipd_[i], iid_[i]);
      best = std::max(best, s[i]);
    }
    if (best < config_.vote_min_power) continue;  // no direction explains it: no vote
    int near_best = 0;
    for (std::size_t i = 0; i < na; ++i) near_best += s[i] >= best - kVoteSpread ? 1 : 0;
    const double vote = 1.0 / near_best;
    for (std::size_t i = 0; i < na; ++i)
      if (s[i] >= best - kVoteSpread) votes_[i] += vote;
  }

  // The directions: the largest smoothed vote sums, min_separation_deg apart.
  std::vector<double>& smooth = smooth_;
  smooth.resize(na);
  for (std::size_t i = 0; i < na; ++i) {
    const double left = i > 0 ? votes_[i - 1] : votes_[i];
    const double right = i + 1 < na ? votes_[i + 1] : votes_[i];
    smooth[i] = 0.25 * left + 0.5 * votes_[i] + 0.25 * right;
  }
  direction_index_.clear();
  directions_deg_.clear();
  std::vector<bool>& excluded = excluded_;
  excluded.assign(na, false);
  double first = 0.0;
  while (static_cast<int>(direction_index_.size()) < config_.max_directions) {
    std::size_t arg = na;
    for (std::size_t i = 0; i < na; ++i) {
      if (excluded[i]) continue;
      // A direction is a local maximum of the votes, not the shoulder of one found before.
      const bool peak =
          (i == 0 || smooth[i] >= smooth[i - 1]) && (i + 1 == na || smooth[i] >= smooth[i + 1]);
      if (peak && (arg == na || smooth[i] > smooth[arg])) arg = i;
    }
    if (arg == na || !(smooth[arg] > 0.0)) break;
    if (direction_index_.empty()) {
      first = smooth[arg];
    } else if (smooth[arg] < config_.min_share * first) {
      break;
    }
    direction_index_.push_back(static_cast<int>(arg));
    directions_deg_.push_back(azimuths_deg_[arg]);
    for (std::size_t i = 0; i < na; ++i) {
      if (std::abs(azimuths_deg_[i] - azimuths_deg_[arg]) < config_.min_separation_deg)
        excluded[i] = true;
    }
  }

  direction_of_peak.assign(peaks.size(), -1);
  // A second direction only from votes of a whole time constant: the first frames after a
  // start (or a turn) hold a few votes, and any stray one is a third of them. Until then only
  // the strongest is reported, so that nothing downstream splits the spectrum by directions
  // whose peaks are all unlabelled.
  if (frames_ < warm_up_frames_ && direction_index_.size() > 1) {
    direction_index_.resize(1);
    directions_deg_.resize(1);
  }
  if (direction_index_.size() < 2) return;
  const std::size_t nd = direction_index_.size();
  std::vector<double>& at_direction = at_direction_;
  at_direction.resize(nd);
  for (std::size_t p = 0; p < peaks.size(); ++p) {
    const InterauralBin& b = peaks[p];
    const double cross = std::abs(b.cross);
    if (!(cross > 0.0)) continue;
    if (b.frequency_hz <= config_.vote_max_hz) {
      for (std::size_t d = 0; d < nd; ++d)
        at_direction[d] = score_[p * na + static_cast<std::size_t>(direction_index_[d])];
    } else {
      model_->at_frequency(b.frequency_hz, directions_deg_, std::span(ipd_).first(nd),
                           std::span(iid_).first(nd));
      for (std::size_t d = 0; d < nd; ++d)
        at_direction[d] =
            steered_power(b.power_left, b.power_right, cross, std::arg(b.cross), ipd_[d], iid_[d]);
    }
    int best = -1;
    double best_score = -2.0;
    double second = -2.0;
    for (std::size_t d = 0; d < nd; ++d) {
      const double v = at_direction[d];
      if (v > best_score) {
        second = best_score;
        best_score = v;
        best = static_cast<int>(d);
      } else if (v > second) {
        second = v;
      }
    }
    if (best_score - second >= config_.margin) direction_of_peak[p] = best;
  }
}

}  // namespace sigtrack::audition

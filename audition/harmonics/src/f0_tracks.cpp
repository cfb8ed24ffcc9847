#include "sigtrack/audition/f0_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace sigtrack::audition {

HarmonicTracker::HarmonicTracker(const HarmonicsConfig& config, double frame_period_s)
    : config_((validate(config), config)), window_frames_(1) {
  if (!(frame_period_s > 0.0)) {
    throw std::invalid_argument("HarmonicTracker: the frame period must be > 0 s");
  }
  window_frames_ = static_cast<std::uint64_t>(std::max<long long>(
      1, std::llround(config.tracking.evidence_window_ms / (1000.0 * frame_period_s))));
  const GroupingConfig& g = config.grouping;
  if (g.f0_candidates == F0Candidates::kSalience) {
    estimator_.emplace(g.f0_min_hz, g.f0_max_hz, g.band_max_hz, g.salience);
  }
}

std::vector<std::uint64_t> HarmonicTracker::live_track_ids() const {
  std::vector<std::uint64_t> ids;
  ids.reserve(tracks_.size());
  for (const Track& t : tracks_) ids.push_back(t.id);
  return ids;
}

std::vector<F0TrackUpdate> HarmonicTracker::process(const PeakFrame& frame,
                                                    const PeakSources* sources) {
  std::vector<double> priors;
  priors.reserve(tracks_.size());
  for (const Track& t : tracks_) priors.push_back(t.last_f0_hz);
  std::vector<F0Estimate> estimates;
  // A group needs min_harmonics peaks of its own: a frame with fewer peaks per voice than that
  // has no more voices to find.
  const int voices_possible =
      std::min<int>(config_.grouping.max_groups, static_cast<int>(frame.peaks.size()) /
                                                     std::max(1, config_.grouping.min_harmonics));
  const bool split =
      sources != nullptr && sources->count() >= 2 && sources->of_peak.size() == frame.peaks.size();
  if (estimator_ && voices_possible > 0) {
    estimates = split ? estimate_by_source(frame, *sources, voices_possible)
                      : estimator_->estimate({frame.above_floor_power, frame.spectrum_first_bin,
                                              frame.bin_hz, frame.sample_rate_hz},
                                             voices_possible, config_.grouping.min_f0_separation);
  }
  const std::vector<HarmonicGroup> groups =
      group_harmonics(frame.peaks, config_.grouping, priors, estimates,
                      split ? std::span<const int>(sources->of_peak) : std::span<const int>());

  // Continuity: nearest (relative F0) group-track pairs first, each side used once.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const double rel = std::abs(groups[g].f0_hz - tracks_[t].last_f0_hz) / tracks_[t].last_f0_hz;
      if (rel <= config_.tracking.continuity_tolerance) pairs.emplace_back(rel, g, t);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> track_of_group(groups.size(), kNone);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const auto& [rel, g, t] : pairs) {
    if (track_of_group[g] != kNone || track_taken[t]) continue;
    track_of_group[g] = t;
    track_taken[t] = true;
  }

  // Tracks without a group this frame: one more frame missed; too many and they end. Survivors
  // keep their order, so indices are remapped.
  std::vector<std::size_t> new_index(tracks_.size(), kNone);
  std::vector<Track> kept;
  kept.reserve(tracks_.size() + groups.size());
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (!track_taken[t] && ++tracks_[t].missed > config_.tracking.max_gap_frames) continue;
    new_index[t] = kept.size();
    kept.push_back(std::move(tracks_[t]));
  }
  tracks_ = std::move(kept);

  std::vector<F0TrackUpdate> updates;
  updates.reserve(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::size_t t = track_of_group[g] == kNone ? kNone : new_index[track_of_group[g]];
    if (t == kNone) {
      Track track;
      track.id = next_id_++;
      track.onset_time_ns = frame.capture_time_ns;
      track.last_f0_hz = groups[g].f0_hz;
      track.frames = 0;
      track.missed = 0;
      track.onset_rise_db = -std::numeric_limits<double>::infinity();  // no group yet
      t = tracks_.size();
      tracks_.push_back(std::move(track));
    }
    updates.push_back(update_track(tracks_[t], groups[g], frame));
  }
  return updates;
}

std::vector<F0Estimate> HarmonicTracker::estimate_by_source(const PeakFrame& frame,
                                                            const PeakSources& sources,
                                                            int voices_possible) {
  // Each bin within a Hann main lobe (+-2 bins, separation.half_width_bins' reason) of a peak
  // belongs to its nearest peak; a direction's part of the spectrum leaves out the bins of the
  // other directions' peaks (two voices' partials a bin apart keep a bin each).
  constexpr int kLobeBins = 2;
  nearest_peak_.resize(frame.above_floor_power.size());
  nearest_peaks(frame.peaks, frame.spectrum_first_bin, kLobeBins, nearest_peak_, nearest_distance_);
  std::vector<F0Estimate> all;
  for (std::size_t s = 0; s < sources.count(); ++s) {
    masked_power_.assign(frame.above_floor_power.begin(), frame.above_floor_power.end());
    for (std::size_t k = 0; k < masked_power_.size(); ++k) {
      if (nearest_peak_[k] < 0) continue;
      const int of = sources.of_peak[static_cast<std::size_t>(nearest_peak_[k])];
      if (of >= 0 && static_cast<std::size_t>(of) != s) masked_power_[k] = 0.0F;
    }
    std::vector<F0Estimate> found = estimator_->estimate(
        {masked_power_, frame.spectrum_first_bin, frame.bin_hz, frame.sample_rate_hz},
        std::min(voices_possible, config_.grouping.max_f0s_per_direction),
        config_.grouping.min_f0_separation);
    for (F0Estimate& e : found) e.source = static_cast<int>(s);
    all.insert(all.end(), found.begin(), found.end());
  }
  // The most salient first, whichever direction: the grouping tries them in this order.
  std::stable_sort(all.begin(), all.end(), [](const F0Estimate& a, const F0Estimate& b) {
    return a.salience > b.salience;
  });
  return all;
}

F0TrackUpdate HarmonicTracker::update_track(Track& track, const HarmonicGroup& group,
                                            const PeakFrame& frame) {
  ++track.frames;
  track.missed = 0;
  track.last_f0_hz = group.f0_hz;
  if (track.frames <= config_.voicing.onset_frames) {
    track.onset_rise_db = std::max(track.onset_rise_db, group.rise_db);
  }
  track.window.push_back({frame.frame_index, group.harmonics, group.power, group.floor_power});
  const std::uint64_t now = frame.frame_index;
  const auto stale = std::find_if(
      track.window.begin(), track.window.end(),
      [this, now](const Observation& o) { return now - o.frame_index < window_frames_; });
  track.window.erase(track.window.begin(), stale);

  // Sum the window's bins per harmonic number.
  const auto slots = static_cast<std::size_t>(config_.grouping.max_harmonic_number) + 1;
  std::vector<InterauralBin> bins(slots);
  std::vector<double> weighted_hz(slots, 0.0);
  double power = 0.0;
  double floor_power = 0.0;
  for (const Observation& o : track.window) {
    power += o.power;
    floor_power += o.floor_power;
    for (const GroupedPeak& h : o.harmonics) {
      const auto n = static_cast<std::size_t>(h.harmonic_number);
      InterauralBin& b = bins[n];
      const double pl = std::norm(h.peak.left);
      const double pr = std::norm(h.peak.right);
      b.cross += h.peak.left * std::conj(h.peak.right);
      b.power_left += pl;
      b.power_right += pr;
      weighted_hz[n] += (pl + pr) * h.peak.frequency_hz;
      ++b.frames;
    }
  }

  F0TrackUpdate u;
  u.track_id = track.id;
  u.onset_time_ns = track.onset_time_ns;
  u.capture_time_ns = frame.capture_time_ns;
  u.centre_time_ns = frame.centre_time_ns;
  u.frame_index = frame.frame_index;
  u.first_sample_index = frame.first_sample_index;
  u.frames = track.frames;
  u.snr_db = 10.0 * std::log10(power / floor_power);
  u.onset_rise_db = track.onset_rise_db;
  u.evidence.f0_hz = group.f0_hz;
  for (std::size_t n = 1; n < slots; ++n) {
    InterauralBin& b = bins[n];
    if (b.frames == 0) continue;
    const double total = b.power_left + b.power_right;
    // A peak of zero power cannot pass the floor; the guard is for a caller's hand-made peaks.
    b.frequency_hz = total > 0.0 ? weighted_hz[n] / total : static_cast<double>(n) * group.f0_hz;
    u.evidence.harmonics.push_back(b);
    u.harmonic_numbers.push_back(static_cast<int>(n));
  }
  const VoicingConfig& v = config_.voicing;
  u.voiced = track.frames >= v.min_track_frames && u.snr_db >= v.min_snr_db &&
             track.onset_rise_db >= v.onset_min_rise_db;
  u.group = group;
  return u;
}

}  // namespace sigtrack::audition

#include "sigtrack/audition/separation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sigtrack::audition {
namespace {

// Below this the overlap-add normaliser is the window's exact zero at a stream's first sample,
// where the numerator is zero too.
constexpr double kNormFloor = 1e-12;

}  // namespace

HarmonicSeparator::HarmonicSeparator(Stft& stft, const SeparationConfig& config)
    : stft_(stft),
      config_(config),
      hop_(stft.config().hop_size),
      n_(stft.config().frame_size),
      tail_frames_((n_ + hop_ - 1) / hop_ - 1) {
  if (config.half_width_bins < 0 || config.half_width_bins > 64) {
    throw std::invalid_argument("HarmonicSeparator: separation.half_width_bins must be in [0, 64]");
  }
  const auto bins = static_cast<std::size_t>(stft.bins());
  owner_.assign(bins, -1);
  owner_power_.assign(bins, 0.0);
  mono_.assign(bins, {});
  masked_.assign(bins, {});
  time_.assign(static_cast<std::size_t>(n_), 0.0F);
}

HarmonicSeparator::TrackState& HarmonicSeparator::state_for(std::uint64_t id,
                                                            const StftFrame& frame) {
  for (TrackState& s : states_) {
    if (s.id == id) return s;
  }
  states_.push_back({id, frame.first_sample_index, frame.capture_time_ns, 0,
                     std::vector<double>(static_cast<std::size_t>(n_), 0.0)});
  return states_.back();
}

SeparatedChunk HarmonicSeparator::emit(TrackState& s, std::size_t count, const StftFrame* frame) {
  SeparatedChunk chunk;
  chunk.track_id = s.id;
  chunk.first_sample_index = s.next_sample;
  chunk.capture_time_ns = s.next_time_ns;
  chunk.samples.resize(count);
  for (std::size_t j = 0; j < count; ++j) {
    const double norm = stft_.synthesis_norm(s.next_sample + j);
    chunk.samples[j] = norm > kNormFloor ? static_cast<float>(s.ola[j] / norm) : 0.0F;
  }
  // Shift the accumulator by what was emitted.
  const auto shift = static_cast<std::ptrdiff_t>(std::min(count, s.ola.size()));
  std::move(s.ola.begin() + shift, s.ola.end(), s.ola.begin());
  std::fill(s.ola.end() - shift, s.ola.end(), 0.0);
  s.next_sample += count;
  const int rate = stft_.config().sample_rate_hz;
  s.next_time_ns = frame != nullptr ? frame->capture_time_ns + sources::frame_offset_ns(count, rate)
                                    : s.next_time_ns + sources::frame_offset_ns(count, rate);
  return chunk;
}

std::vector<SeparatedChunk> HarmonicSeparator::process(const StftFrame& frame,
                                                       std::span<const F0TrackUpdate> updates) {
  if (frame.channels < 2 || frame.bins != stft_.bins()) {
    throw std::invalid_argument("HarmonicSeparator::process: the frame is not of this STFT");
  }
  std::vector<SeparatedChunk> out;
  // A state that is not at this frame's position (frames were skipped) ends as it is.
  for (auto it = states_.begin(); it != states_.end();) {
    if (it->next_sample != frame.first_sample_index) {
      SeparatedChunk c = emit(*it, static_cast<std::size_t>(n_ - hop_), nullptr);
      c.last = true;
      out.push_back(std::move(c));
      it = states_.erase(it);
    } else {
      ++it;
    }
  }

  // Bin ownership: a bin two peaks' ranges share goes to the peak whose main lobe puts more
  // power there, P_peak |W(bin - f_peak)|^2 (for equal peaks: the nearer one).
  std::fill(owner_.begin(), owner_.end(), -1);
  std::fill(owner_power_.begin(), owner_power_.end(), 0.0);
  const int bins = stft_.bins();
  const int w = config_.half_width_bins;
  const double bin_hz = stft_.bin_hz();
  const WindowKind window = stft_.config().window;
  for (std::size_t i = 0; i < updates.size(); ++i) {
    for (const GroupedPeak& h : updates[i].group.harmonics) {
      const double centre = h.peak.frequency_hz / bin_hz;
      for (int b = std::max(0, h.peak.bin - w); b <= std::min(bins - 1, h.peak.bin + w); ++b) {
        const auto k = static_cast<std::size_t>(b);
        const double leak = window_transform(window, b - centre);
        const double there = h.peak.power * leak * leak;
        if (owner_[k] < 0 || there > owner_power_[k]) {
          owner_[k] = static_cast<int>(i);
          owner_power_[k] = there;
        }
      }
    }
  }
  // Mono (mean magnitude, left phase) on the owned bins only.
  const auto left = frame.channel(0);
  const auto right = frame.channel(1);
  for (std::size_t k = 0; k < owner_.size(); ++k) {
    if (owner_[k] < 0) continue;
    const float al = std::abs(left[k]);
    const float ar = std::abs(right[k]);
    mono_[k] = al > 0.0F ? left[k] * (0.5F * (al + ar) / al) : right[k];
  }

  for (auto& s : states_) ++s.frames_since_update;
  for (std::size_t i = 0; i < updates.size(); ++i) {
    std::fill(masked_.begin(), masked_.end(), std::complex<float>{});
    for (std::size_t k = 0; k < owner_.size(); ++k) {
      if (owner_[k] == static_cast<int>(i)) masked_[k] = mono_[k];
    }
    stft_.inverse_frame(masked_, time_);
    TrackState& s = state_for(updates[i].track_id, frame);
    for (std::size_t j = 0; j < time_.size(); ++j) s.ola[j] += time_[j];
    s.frames_since_update = 0;
  }

  for (auto it = states_.begin(); it != states_.end();) {
    SeparatedChunk c = emit(*it, static_cast<std::size_t>(hop_), &frame);
    const bool done = it->frames_since_update >= tail_frames_;
    c.last = done;
    out.push_back(std::move(c));
    it = done ? states_.erase(it) : it + 1;
  }
  return out;
}

std::vector<SeparatedChunk> HarmonicSeparator::flush() {
  std::vector<SeparatedChunk> out;
  for (TrackState& s : states_) {
    SeparatedChunk c = emit(s, static_cast<std::size_t>(n_ - hop_), nullptr);
    c.last = true;
    out.push_back(std::move(c));
  }
  states_.clear();
  return out;
}

}  // namespace sigtrack::audition

#include "sigtrack/audition/stft.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sigtrack::audition {
std::vector<float> make_window(WindowKind kind, int n) {
  if (n <= 0) throw std::invalid_argument("make_window: length must be > 0");
  std::vector<float> w(static_cast<std::size_t>(n));
  const double step = 2.0 * std::numbers::pi / static_cast<double>(n);  // periodic (DFT-even)
  for (int i = 0; i < n; ++i) {
    const double x = step * static_cast<double>(i);
    double v = 0.0;
    switch (kind) {
      case WindowKind::kHann:
        v = 0.5 - 0.5 * std::cos(x);
        break;
      case WindowKind::kBlackman:  // the classic (exact-zero-free) Blackman, -58 dB side lobes
        v = 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x);
        break;
    }
    w[static_cast<std::size_t>(i)] = static_cast<float>(v);
  }
  return w;
}

double window_transform(WindowKind kind, double d) {
  const auto sinc = [](double x) {
    return std::abs(x) < 1e-9 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
  };
  switch (kind) {
    case WindowKind::kHann:
      // 0.5 sinc(d) + 0.25 (sinc(d - 1) + sinc(d + 1)), normalised by 0.5.
      return std::abs(sinc(d) + 0.5 * (sinc(d - 1.0) + sinc(d + 1.0)));
    case WindowKind::kBlackman:
      return std::abs(0.42 * sinc(d) + 0.25 * (sinc(d - 1.0) + sinc(d + 1.0)) +
                      0.04 * (sinc(d - 2.0) + sinc(d + 2.0))) /
             0.42;
  }
  return 0.0;
}

Stft::Stft(const StftConfig& config)
    : config_((validate(config), config)),
      fft_(config.frame_size),
      inverse_fft_(config.frame_size) {
  const int n = config_.frame_size;
  window_ = make_window(config_.window, n);
  const double sum = std::accumulate(window_.begin(), window_.end(), 0.0);
  scaled_window_.resize(window_.size());
  window_squared_.resize(window_.size());
  for (std::size_t i = 0; i < window_.size(); ++i) {
    scaled_window_[i] = static_cast<float>(window_[i] * 2.0 / sum);
    window_squared_[i] = static_cast<double>(window_[i]) * window_[i];
  }
  inverse_scale_ = static_cast<float>(sum / (2.0 * n));
  ring_.assign(static_cast<std::size_t>(config_.channels),
               std::vector<float>(static_cast<std::size_t>(n), 0.0F));
  frame_.channels = config_.channels;
  frame_.bins = bins();
  frame_.values.resize(static_cast<std::size_t>(config_.channels) *
                       static_cast<std::size_t>(bins()));
}

clock::Nanos Stft::time_of(std::uint64_t sample_index) const {
  for (auto it = anchors_.rbegin(); it != anchors_.rend(); ++it) {
    if (it->sample_index <= sample_index) {
      return it->capture_time_ns +
             sources::frame_offset_ns(sample_index - it->sample_index, config_.sample_rate_hz);
    }
  }
  // Unreachable: the first anchor is at or before every sample still in the ring.
  throw std::logic_error("Stft: no capture time for a sample");
}

std::size_t Stft::push(clock::Nanos capture_time_ns, std::span<const float> interleaved,
                       const FrameSink& sink) {
  const auto channels = static_cast<std::size_t>(config_.channels);
  if (interleaved.size() % channels != 0) {
    throw std::invalid_argument("Stft::push: " + std::to_string(interleaved.size()) +
                                " samples is not a whole number of " + std::to_string(channels) +
                                "-channel sample frames");
  }
  const std::size_t frames = interleaved.size() / channels;
  if (frames == 0) return 0;
  anchors_.push_back({samples_pushed_, capture_time_ns});

  const auto n = static_cast<std::uint64_t>(config_.frame_size);
  const auto hop = static_cast<std::uint64_t>(config_.hop_size);
  std::size_t emitted = 0;
  std::size_t done = 0;
  while (done < frames) {
    const std::uint64_t frame_end = next_frame_index_ * hop + n;
    const auto take = static_cast<std::size_t>(
        std::min<std::uint64_t>(frames - done, frame_end - samples_pushed_));
    // Deinterleave into the rings (position samples_pushed_ mod N, wrapping once at most).
    auto pos = static_cast<std::size_t>(samples_pushed_ % n);
    const float* src = interleaved.data() + done * channels;
    for (std::size_t i = 0; i < take; ++i) {
      for (std::size_t c = 0; c < channels; ++c) ring_[c][pos] = src[i * channels + c];
      if (++pos == n) pos = 0;
    }
    samples_pushed_ += take;
    done += take;
    if (samples_pushed_ == frame_end) {
      emit_frame(sink);
      ++emitted;
    }
  }
  return emitted;
}

std::vector<StftFrame> Stft::push(clock::Nanos capture_time_ns,
                                  std::span<const float> interleaved) {
  std::vector<StftFrame> out;
  push(capture_time_ns, interleaved, [&out](const StftFrame& f) { out.push_back(f); });
  return out;
}

std::vector<StftFrame> Stft::push(const sources::AudioBlock& block) {
  if (block.format.sample_rate_hz != config_.sample_rate_hz ||
      block.format.channels != config_.channels) {
    throw std::invalid_argument("Stft::push: audio block of " +
                                std::to_string(block.format.sample_rate_hz) + " Hz, " +
                                std::to_string(block.format.channels) + " channels; expected " +
                                std::to_string(config_.sample_rate_hz) + " Hz, " +
                                std::to_string(config_.channels) + " channels");
  }
  return push(block.capture_time_ns, block.samples);
}

void Stft::emit_frame(const FrameSink& sink) {
  const auto n = static_cast<std::size_t>(config_.frame_size);
  const std::size_t half = n / 2;
  const std::uint64_t start = next_frame_index_ * static_cast<std::uint64_t>(config_.hop_size);
  const auto ring_start = static_cast<std::size_t>(start % n);
  const auto b = static_cast<std::size_t>(bins());
  float* t = fft_.time();
  for (std::size_t c = 0; c < ring_.size(); ++c) {
    const std::vector<float>& r = ring_[c];
    // Windowed sample i goes to FFT input (i + N/2) mod N: the phase reference is the centre.
    // In runs of i where neither the ring index nor the FFT index wraps, one plain loop each.
    const std::size_t ring_wrap = n - ring_start;  // i where the ring index wraps
    std::size_t cuts[4] = {0, std::min(ring_wrap, half), std::max(ring_wrap, half), n};
    if (ring_wrap >= n) cuts[1] = cuts[2] = half;
    for (std::size_t s = 0; s + 1 < 4; ++s) {
      const std::size_t from = cuts[s];
      const std::size_t to = cuts[s + 1];
      if (from >= to) continue;
      const float* src = r.data() + (ring_start + from) % n;
      float* dst = t + (from + half) % n;
      const float* w = scaled_window_.data() + from;
      for (std::size_t k = 0; k < to - from; ++k) dst[k] = src[k] * w[k];
    }
    fft_.forward();
    std::copy(fft_.freq(), fft_.freq() + b,
              frame_.values.begin() + static_cast<std::ptrdiff_t>(c * b));
  }
  frame_.index = next_frame_index_;
  frame_.first_sample_index = start;
  frame_.capture_time_ns = time_of(start);
  frame_.centre_time_ns = time_of(start + half);
  ++next_frame_index_;
  // Anchors before the next frame's first sample are no longer needed.
  const std::uint64_t next_start = next_frame_index_ * static_cast<std::uint64_t>(config_.hop_size);
  while (anchors_.size() >= 2 && anchors_[1].sample_index <= next_start) anchors_.pop_front();
  if (sink) sink(frame_);
}

void Stft::inverse_frame(std::span<const std::complex<float>> spectrum, std::span<float> out) {
  const auto n = static_cast<std::size_t>(config_.frame_size);
  if (spectrum.size() != static_cast<std::size_t>(bins()) || out.size() != n) {
    throw std::invalid_argument("Stft::inverse_frame: expected " + std::to_string(bins()) +
                                " bins in and " + std::to_string(n) + " samples out");
  }
  std::copy(spectrum.begin(), spectrum.end(), inverse_fft_.freq());
  inverse_fft_.inverse();
  const float* t = inverse_fft_.time();
  const std::size_t half = n / 2;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t src = i + half;
    if (src >= n) src -= n;
    out[i] = t[src] * inverse_scale_ * window_[i];
  }
}

double Stft::synthesis_norm(std::uint64_t s) const {
  const auto n = static_cast<std::uint64_t>(config_.frame_size);
  const auto hop = static_cast<std::uint64_t>(config_.hop_size);
  const std::uint64_t m_max = s / hop;
  const std::uint64_t m_min = s + 1 > n ? (s + 1 - n + hop - 1) / hop : 0;
  double sum = 0.0;
  for (std::uint64_t m = m_min; m <= m_max; ++m) {
    sum += window_squared_[static_cast<std::size_t>(s - m * hop)];
  }
  return sum;
}

}  // namespace sigtrack::audition

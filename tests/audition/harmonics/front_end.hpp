#pragma once
// The front end chained for tests: STFT -> peaks -> F0 tracks (-> separation), over one
// interleaved stereo signal.

#include <functional>
#include <span>
#include <vector>

#include "sigtrack/audition/f0_tracks.hpp"
#include "sigtrack/audition/peaks.hpp"
#include "sigtrack/audition/separation.hpp"
#include "sigtrack/audition/stft.hpp"

namespace sigtrack::audition::test {

struct FrontEndRun {
  std::vector<PeakFrame> frames;
  std::vector<std::vector<F0TrackUpdate>> updates;  // per frame
  std::vector<SeparatedChunk> chunks;               // when separating
};

struct FrontEnd {
  SpectrumConfig spectrum;
  HarmonicsConfig harmonics;
  bool separate = false;
  bool separate_voiced_only = true;

  FrontEndRun run(std::span<const float> interleaved, std::size_t block_frames = 1024) const {
    Stft stft(spectrum.stft);
    PeakDetector detector(spectrum);
    HarmonicTracker tracker(harmonics, stft.frame_period_s());
    HarmonicSeparator separator(stft, harmonics.separation);
    FrontEndRun out;
    const auto channels = static_cast<std::size_t>(spectrum.stft.channels);
    const std::size_t total = interleaved.size() / channels;
    for (std::size_t pos = 0; pos < total; pos += block_frames) {
      const std::size_t n = std::min(block_frames, total - pos);
      stft.push(sources::frame_offset_ns(pos, spectrum.stft.sample_rate_hz),
                interleaved.subspan(pos * channels, n * channels), [&](const StftFrame& f) {
                  out.frames.push_back(detector.process(f));
                  out.updates.push_back(tracker.process(out.frames.back()));
                  if (separate) {
                    std::vector<F0TrackUpdate> chosen;
                    for (const auto& u : out.updates.back()) {
                      if (u.voiced || !separate_voiced_only) chosen.push_back(u);
                    }
                    auto chunks = separator.process(f, chosen);
                    out.chunks.insert(out.chunks.end(), chunks.begin(), chunks.end());
                  }
                });
    }
    if (separate) {
      auto chunks = separator.flush();
      out.chunks.insert(out.chunks.end(), chunks.begin(), chunks.end());
    }
    return out;
  }
};

}  // namespace sigtrack::audition::test

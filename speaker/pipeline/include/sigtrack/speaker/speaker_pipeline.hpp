#pragma once
// The Speaker module's algorithm, audio blocks in and speaker events out (paper 2 §3.3):
//   the ears mixed to mono -> resampled to the feature rate (libsoxr) -> voice activity
//   (10 ms frames) -> MFCC + deltas (streaming, the same frames as SpeechFeatureExtractor)
//   -> a sliding window of the last window_ms of voiced frames (cleared after a pause of
//   reset_after_silence_ms: the next talker starts afresh; one speaker at a time)
//   -> every cycle_ms of audio (200 ms, paper 2 Table 2), when the window holds at least
//   min_voiced_ms and new speech came since the last decision: the window normalised, scored
//   against every enrolled speaker, and one SpeakerEvent with the 5-best and their reliability,
//   or "unknown".
// No sockets, no files, no threads: the node's main feeds it blocks.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/speaker/speaker_config.hpp"
#include "sigtrack/speaker/speaker_database.hpp"

namespace sigtrack::speaker {

struct SpeakerPipelineStats {
  std::uint64_t input_frames = 0;    // sample frames fed
  std::uint64_t feature_frames = 0;  // 10 ms feature frames made
  std::uint64_t voiced_frames = 0;
  std::uint64_t events = 0;
  std::uint64_t unknown_events = 0;
  std::uint64_t gaps = 0;  // discontinuities in the input (e.g. an ALSA overrun): restarted
};

class SpeakerPipeline {
 public:
  // Any rate (resampled) and channel count (channels 0 and 1, the ears, are averaged). Throws
  // std::invalid_argument when the database has no background model or was made with other
  // features than config.features (the message shows both).
  SpeakerPipeline(const SpeakerConfig& config, const SpeakerDatabase& db,
                  const sources::AudioFormat& input);
  ~SpeakerPipeline();
  SpeakerPipeline(const SpeakerPipeline&) = delete;
  SpeakerPipeline& operator=(const SpeakerPipeline&) = delete;

  // Appends the events of every decision the block completed. Events carry
  // header.capture_time_ns = local_capture_time_ns = span_end_time_ns, the end of the last voiced
  // frame used, in the source's time base; the node restamps them for the network.
  void process(const sources::AudioBlock& block, std::vector<v1::SpeakerEvent>& events);
  // End of input: the held-back samples are processed and a last decision is made.
  void finish(std::vector<v1::SpeakerEvent>& events);

  const SpeakerPipelineStats& stats() const;
  const std::vector<std::string>& speakers() const;
  // "3 speakers, 32 Gaussians, mfcc 8000 Hz ..., window 2000 ms every 200 ms" for logs.
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigtrack::speaker

#pragma once
// Audio input behind one interface, one backend per scheme (modelled on cubeb). Built in:
// file: (libsndfile: WAV, FLAC and whatever else it reads; 16/24/32-bit integer and float).
// alsa: (sig-sound) and sim: (the simulator) register themselves with register_audio_backend().
//
// Capture times are in the source's time base: for a recording, start + frame_index / rate with
// start = 0 or the sidecar's start_time_ns (see recording_time.hpp).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sources {

struct AudioFormat {
  int sample_rate_hz = 0;
  int channels = 0;
  friend bool operator==(const AudioFormat&, const AudioFormat&) = default;
};

struct AudioBlock {
  clock::Nanos capture_time_ns = 0;  // time of the first frame, source time base
  std::uint64_t first_frame_index = 0;
  AudioFormat format;
  std::vector<float> samples;  // interleaved, [-1, 1] (a float file may exceed it)

  std::size_t frames() const {
    return format.channels > 0 ? samples.size() / static_cast<std::size_t>(format.channels) : 0;
  }
};

struct AudioSourceOptions {
  Pace pace = Pace::kFast;
  // Refuse an input whose rate or channel count differs (no silent resampling or remixing).
  std::optional<int> expect_sample_rate_hz;
  std::optional<int> expect_channels;
  // Capture time of the first frame; overrides the sidecar. Recordings only.
  std::optional<clock::Nanos> start_time_ns;
};

class AudioSource {
 public:
  virtual ~AudioSource();
  virtual AudioFormat format() const = 0;
  // Up to `frames` frames (frames > 0); std::nullopt at end of stream. Blocks for live sources
  // and, with Pace::kRealtime, until the block's end time has passed since the first read.
  virtual std::optional<AudioBlock> read(std::size_t frames) = 0;
  // "file:x.wav (48000 Hz, 2 ch, ...)" for logs.
  virtual std::string describe() const = 0;
};

// Time of frame `frame_index` after the stream's start: frame_index / rate, truncated to the
// nanosecond and computed without overflow or drift for any stream length.
clock::Nanos frame_offset_ns(std::uint64_t frame_index, int sample_rate_hz);

// Picks the backend registered for uri.scheme. Throws SourceError when none is built in this
// build (the message names who provides it) or the input cannot be opened.
std::unique_ptr<AudioSource> open_audio_source(const InputUri& uri,
                                               const AudioSourceOptions& options,
                                               clock::Clock& clock);

using AudioBackendFactory = std::function<std::unique_ptr<AudioSource>(
    const InputUri&, const AudioSourceOptions&, clock::Clock&)>;

// Installs (or, with an empty factory, removes) the backend for a scheme; returns the one it
// replaced (empty if none), so a test can restore it. Thread-safe.
AudioBackendFactory register_audio_backend(InputUri::Scheme scheme, AudioBackendFactory factory);
bool has_audio_backend(InputUri::Scheme scheme);

}  // namespace sigtrack::sources

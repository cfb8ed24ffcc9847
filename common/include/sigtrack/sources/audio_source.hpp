#pragma once
// Audio input behind one interface, one backend per scheme (modelled on cubeb). Built in:
// file: (libsndfile: WAV, FLAC and whatever else it reads; 16/24/32-bit integer and float) and
// alsa: (live capture through alsa-lib, for sig-sound and sig-speaker; see CaptureOptions).
// sim: (the simulator) registers itself with register_audio_backend().
//
// Capture times are in the source's time base: for a recording, start + frame_index / rate with
// start = 0 or the sidecar's start_time_ns (see recording_time.hpp). For alsa: they are in the
// injected clock's time base: the clock read just after the samples were taken from ALSA, minus
// the age of ALSA's status timestamp and minus the frames still buffered (snd_pcm_status delay,
// which counts the hardware FIFO too) and the block's own frames. The frame index counts frames
// the device captured, so after an overrun it jumps by the frames lost (measured on that clock).
//
// alsa: never ends (read() does not return std::nullopt): overruns (xruns) and suspends are
// logged with a rate limit, recovered and counted (CaptureCounters); a read that gets no frame
// within CaptureOptions::read_timeout_ms returns the frames it has, or throws SourceError when it
// has none, so a stalled device never hangs its node.

#include <spdlog/fwd.h>

#include <atomic>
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

// How a live capture device (alsa:) is opened. Recordings ignore it. The node fills it from its
// config (sound.yaml: "48 KHz and 16-bit quantization", both papers); the defaults are those.
struct CaptureOptions {
  int sample_rate_hz = 48000;
  // 16 (S16_LE) or 32 (S32_LE; 24-bit converters deliver in it). Samples come back in [-1, 1].
  int sample_bits = 16;
  // Which device channel becomes each channel of a block, in this order: left ear, right ear
  // and optionally inner left, inner right (SIG's two body microphones, the reference for
  // motor-noise cancellation). 2 or 4 distinct entries, each < device_channels.
  std::vector<int> channel_map = {0, 1};
  // Channels to open the device with; 0 = the highest channel_map entry + 1.
  int device_channels = 0;
  // ALSA period and ring buffer, in frames (ours: 10 ms periods, 200 ms of slack so a node that
  // stalls for a few cycles does not overrun). The device may round them; describe() says what
  // it took.
  int period_frames = 480;
  int buffer_frames = 9600;
  // A read that gets no frame for this long gives up (see the header comment).
  int read_timeout_ms = 1000;
  // At most one overrun/suspend warning per interval; the ones in between are summed into it.
  int xrun_log_interval_ms = 1000;
};

// What a live source counts while it runs; the caller owns it and may read it from any thread.
struct CaptureCounters {
  std::atomic<std::uint64_t> xruns{0};        // overruns (-EPIPE) recovered
  std::atomic<std::uint64_t> suspends{0};     // suspends (-ESTRPIPE) recovered
  std::atomic<std::uint64_t> frames_lost{0};  // frames skipped by the frame index after them
};

struct AudioSourceOptions {
  Pace pace = Pace::kFast;
  // Refuse an input whose rate or channel count differs (no silent resampling or remixing).
  std::optional<int> expect_sample_rate_hz;
  std::optional<int> expect_channels;
  // Capture time of the first frame; overrides the sidecar. Recordings only.
  std::optional<clock::Nanos> start_time_ns;
  // Polled while a read waits for start_time_ns (up to kMaxStartHoldNs, recorder.hpp): when it
  // says stop (a node told to shut down), that read returns end of stream at once. Null: wait.
  std::function<bool()> stop_requested;
  // Live capture (alsa:) only.
  CaptureOptions capture;
  std::shared_ptr<CaptureCounters> counters;  // may be null
  std::shared_ptr<spdlog::logger> logger;     // null: spdlog's default logger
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

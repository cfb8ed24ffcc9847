#pragma once
// alsa: capture, split at the few PCM calls the read loop makes. AlsaCaptureSource holds the
// logic (channel map, sample conversion, capture times, overrun/suspend recovery, timeouts)
// and talks to the device only through CapturePcm, so that logic can be tested with a scripted
// device: no sound card and no ALSA plugin without hardware makes an overrun on demand (the
// file plugin over "null" is always ready and never overruns).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/audio_source.hpp"

namespace sigtrack::sources::details {

// What the device agreed to (hardware parameters after negotiation).
struct PcmSetup {
  int sample_rate_hz = 0;
  int channels = 0;     // device channels, interleaved in a frame
  int sample_bits = 0;  // 16 (S16_LE) or 32 (S32_LE)
  std::size_t period_frames = 0;
  std::size_t buffer_frames = 0;
};

// The non-blocking PCM calls the reader needs; return codes are ALSA's (0 or frames, -errno).
class CapturePcm {
 public:
  virtual ~CapturePcm() = default;
  virtual const PcmSetup& setup() const = 0;
  // snd_pcm_readi, non-blocking: frames read (may be fewer than asked; starts a prepared
  // stream), -EAGAIN when none is ready, -EPIPE (overrun), -ESTRPIPE (suspended), other -errno.
  virtual long read(void* interleaved, std::size_t frames) = 0;
  // Blocks until frames are ready or the stream reports an error (1), or until timeout_ns has
  // passed (0); a negative ALSA code when waiting itself fails.
  virtual int wait(clock::Nanos timeout_ns) = 0;
  virtual int prepare() = 0;
  // snd_pcm_resume: 0, -EAGAIN (the device is not awake yet) or -ENOSYS (cannot: prepare).
  virtual int resume() = 0;
  // Frames captured and not yet read, hardware FIFO included (snd_pcm_status delay), and how old
  // that figure is: now minus the status timestamp (0 when the device gives none).
  struct Delay {
    long frames = 0;
    clock::Nanos age_ns = 0;
  };
  virtual Delay delay() = 0;
};

class AlsaCaptureSource final : public AudioSource {
 public:
  // `text` is the URI for messages ("alsa:hw:1,0"). Checks options.capture against the setup.
  AlsaCaptureSource(std::string text, std::unique_ptr<CapturePcm> pcm,
                    const AudioSourceOptions& options, clock::Clock& clock);
  ~AlsaCaptureSource() override;

  AudioFormat format() const override { return format_; }
  std::optional<AudioBlock> read(std::size_t frames) override;
  std::string describe() const override;

 private:
  void recover(long error);
  void note_gap(std::uint64_t lost);
  void convert(std::size_t frames, std::vector<float>& out) const;

  std::string text_;
  std::unique_ptr<CapturePcm> pcm_;
  clock::Clock* clock_;
  CaptureOptions capture_;
  std::shared_ptr<CaptureCounters> counters_;
  std::shared_ptr<spdlog::logger> logger_;
  AudioFormat format_;
  std::vector<unsigned char> raw_;  // one read's device frames

  std::uint64_t next_frame_ = 0;
  bool started_ = false;
  clock::Nanos next_capture_ns_ = 0;  // expected capture time of frame next_frame_
  bool gap_pending_ = false;          // an overrun/suspend happened since the last block
  const char* gap_kind_ = "";
  // Rate-limited warnings: gaps since the last one written.
  bool logged_once_ = false;
  clock::Nanos last_log_ns_ = 0;
  std::uint64_t unlogged_gaps_ = 0;
  std::uint64_t unlogged_lost_ = 0;
};

// Opens `device` for capture with the requested options (the real alsa-lib path). Throws
// SourceError naming the device and what ALSA said.
std::unique_ptr<CapturePcm> open_alsa_pcm(const std::string& device, const std::string& text,
                                          const CaptureOptions& capture);

// The factory registered for alsa:.
std::unique_ptr<AudioSource> open_alsa_audio_source(const InputUri& uri,
                                                    const AudioSourceOptions& options,
                                                    clock::Clock& clock);

}  // namespace sigtrack::sources::details

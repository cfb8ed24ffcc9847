// alsa: live capture through alsa-lib (sig-sound; sig-speaker shares the microphones through the
// dsnoop PCM of config/alsa/asoundrc-dsnoop). The device is opened non-blocking, so a busy or
// stalled device never blocks: reads poll with a timeout. Samples are read interleaved
// (snd_pcm_readi), which is also what the file plugin's `infile` feeds, so the tests exercise
// this same path without a sound card.

#include <alsa/asoundlib.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "details/alsa_capture.hpp"

namespace sigtrack::sources::details {
namespace {

// ---- ALSA's own error text ---------------------------------------------------------------
// alsa-lib explains a failure ("Unknown PCM foo", "cannot find card '3'") only through its
// process-wide error handler, which prints to stderr by default. We install one handler (once,
// on the first open) that collects the messages into the active ScopedAlsaErrors of the calling
// thread, so they go into the SourceError, and prints them as the default handler does otherwise.

thread_local std::string* t_alsa_errors = nullptr;

void alsa_error_handler(const char* file, int line, const char* function, int err, const char* fmt,
                        ...) {
  char message[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(message, sizeof(message), fmt, args);
  va_end(args);
  if (t_alsa_errors != nullptr) {
    if (!t_alsa_errors->empty()) *t_alsa_errors += "; ";
    *t_alsa_errors += message;
    if (err != 0) *t_alsa_errors += std::string(": ") + snd_strerror(err);
    return;
  }
  std::fprintf(stderr, "ALSA lib %s:%i:(%s) %s%s%s\n", file, line, function, message,
               err != 0 ? ": " : "", err != 0 ? snd_strerror(err) : "");
}

class ScopedAlsaErrors {
 public:
  ScopedAlsaErrors() : previous_(t_alsa_errors) {
    static std::once_flag installed;
    std::call_once(installed, [] { snd_lib_error_set_handler(&alsa_error_handler); });
    t_alsa_errors = &text_;
  }
  ~ScopedAlsaErrors() { t_alsa_errors = previous_; }
  ScopedAlsaErrors(const ScopedAlsaErrors&) = delete;
  ScopedAlsaErrors& operator=(const ScopedAlsaErrors&) = delete;

  // "ALSA's message (strerror)" for a failed call returning `err`.
  std::string explain(int err) const {
    const std::string code = snd_strerror(err);
    return text_.empty() ? code : text_ + " (" + code + ")";
  }

 private:
  std::string text_;
  std::string* previous_;
};

snd_pcm_format_t format_for_bits(int bits) {
  return bits == 32 ? SND_PCM_FORMAT_S32_LE : SND_PCM_FORMAT_S16_LE;
}

std::string formats_offered(snd_pcm_t* pcm, snd_pcm_hw_params_t* hw) {
  std::string out;
  for (const auto f : {SND_PCM_FORMAT_S16_LE, SND_PCM_FORMAT_S24_LE, SND_PCM_FORMAT_S24_3LE,
                       SND_PCM_FORMAT_S32_LE, SND_PCM_FORMAT_FLOAT_LE}) {
    if (snd_pcm_hw_params_test_format(pcm, hw, f) == 0) {
      if (!out.empty()) out += ", ";
      out += snd_pcm_format_name(f);
    }
  }
  return out.empty() ? "none of S16_LE, S24_LE, S24_3LE, S32_LE, FLOAT_LE" : out;
}

clock::Nanos monotonic_now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<clock::Nanos>(ts.tv_sec) * clock::kNanosPerSecond + ts.tv_nsec;
}

// ---- the real device -----------------------------------------------------------------------

class AlsaPcm final : public CapturePcm {
 public:
  AlsaPcm(const std::string& device, const std::string& text, const CaptureOptions& capture) {
    ScopedAlsaErrors errors;
    const std::string what = text + ": cannot open ALSA capture device '" + device + "': ";
    // Non-blocking: a device another program holds fails with EBUSY instead of waiting for it.
    int err = snd_pcm_open(&pcm_, device.c_str(), SND_PCM_STREAM_CAPTURE, SND_PCM_NONBLOCK);
    if (err < 0) {
      pcm_ = nullptr;
      std::string hint;
      if (err == -EBUSY) {
        hint =
            "; another program is capturing from it: share it through dsnoop "
            "(config/alsa/asoundrc-dsnoop)";
      }
      throw SourceError(what + errors.explain(err) + hint);
    }
    try {
      configure(device, text, capture, errors);
    } catch (...) {
      snd_pcm_close(pcm_);
      throw;
    }
  }
  ~AlsaPcm() override {
    if (pcm_ != nullptr) snd_pcm_close(pcm_);
  }
  AlsaPcm(const AlsaPcm&) = delete;
  AlsaPcm& operator=(const AlsaPcm&) = delete;

  const PcmSetup& setup() const override { return setup_; }

  long read(void* interleaved, std::size_t frames) override {
    return static_cast<long>(snd_pcm_readi(pcm_, interleaved, frames));
  }

  int wait(clock::Nanos timeout_ns) override {
    const int count = snd_pcm_poll_descriptors_count(pcm_);
    if (count <= 0) return count < 0 ? count : -EINVAL;
    fds_.resize(static_cast<std::size_t>(count));
    const int filled = snd_pcm_poll_descriptors(pcm_, fds_.data(), static_cast<unsigned>(count));
    if (filled < 0) return filled;
    const clock::Nanos deadline = monotonic_now_ns() + timeout_ns;
    for (;;) {
      const clock::Nanos left = deadline - monotonic_now_ns();
      if (left <= 0) return 0;
      // Round up so a wait never ends before its deadline.
      const auto ms = static_cast<int>(
          std::min<clock::Nanos>((left + clock::kNanosPerMilli - 1) / clock::kNanosPerMilli,
                                 std::numeric_limits<int>::max()));
      const int ready = ::poll(fds_.data(), static_cast<nfds_t>(filled), ms);
      if (ready < 0) {
        if (errno == EINTR) continue;
        return -errno;
      }
      if (ready == 0) return 0;
      unsigned short revents = 0;
      const int rc = snd_pcm_poll_descriptors_revents(pcm_, fds_.data(),
                                                      static_cast<unsigned>(filled), &revents);
      if (rc < 0) return rc;
      // POLLERR: the stream is in overrun or suspended; the next read says which.
      if ((revents & (POLLIN | POLLERR | POLLHUP)) != 0) return 1;
    }
  }

  int prepare() override { return snd_pcm_prepare(pcm_); }
  int resume() override { return snd_pcm_resume(pcm_); }

  Delay delay() override {
    snd_pcm_status_t* status = nullptr;
    snd_pcm_status_alloca(&status);
    Delay d;
    if (snd_pcm_status(pcm_, status) < 0) return d;
    d.frames = std::max<long>(0, static_cast<long>(snd_pcm_status_get_delay(status)));
    snd_htimestamp_t ts{};
    snd_pcm_status_get_htstamp(status, &ts);
    const clock::Nanos stamp_ns =
        static_cast<clock::Nanos>(ts.tv_sec) * clock::kNanosPerSecond + ts.tv_nsec;
    // We asked for CLOCK_MONOTONIC stamps; a plugin that ignores that (or gives none) yields an
    // age outside [0, one buffer], which cannot be right: then the figure is taken as fresh.
    const clock::Nanos age = monotonic_now_ns() - stamp_ns;
    const clock::Nanos buffer_ns = frame_offset_ns(setup_.buffer_frames, setup_.sample_rate_hz);
    if (stamp_ns != 0 && age >= 0 && age <= buffer_ns) d.age_ns = age;
    return d;
  }

 private:
  void configure(const std::string& device, const std::string& text, const CaptureOptions& capture,
                 const ScopedAlsaErrors& errors) {
    const std::string name = text + ": ALSA device '" + device + "' ";
    snd_pcm_hw_params_t* hw = nullptr;
    snd_pcm_hw_params_alloca(&hw);
    int err = snd_pcm_hw_params_any(pcm_, hw);
    if (err < 0) throw SourceError(name + "has no capture configuration: " + errors.explain(err));
    if (snd_pcm_hw_params_set_access(pcm_, hw, SND_PCM_ACCESS_RW_INTERLEAVED) < 0) {
      throw SourceError(name + "does not allow interleaved reads (use plughw: instead of hw:)");
    }
    const snd_pcm_format_t format = format_for_bits(capture.sample_bits);
    if (snd_pcm_hw_params_set_format(pcm_, hw, format) < 0) {
      throw SourceError(name + "does not capture " + snd_pcm_format_name(format) + " (it offers " +
                        formats_offered(pcm_, hw) +
                        "; set sample_bits to match, or use plughw: to convert)");
    }
    const int channels = device_channels(capture);
    if (snd_pcm_hw_params_set_channels(pcm_, hw, static_cast<unsigned>(channels)) < 0) {
      unsigned lo = 0, hi = 0;
      snd_pcm_hw_params_get_channels_min(hw, &lo);
      snd_pcm_hw_params_get_channels_max(hw, &hi);
      throw SourceError(name + "cannot capture " + std::to_string(channels) +
                        " channels (it offers " + std::to_string(lo) + "-" + std::to_string(hi) +
                        ")");
    }
    if (snd_pcm_hw_params_set_rate(pcm_, hw, static_cast<unsigned>(capture.sample_rate_hz), 0) <
        0) {
      unsigned lo = 0, hi = 0;
      int dir = 0;
      snd_pcm_hw_params_get_rate_min(hw, &lo, &dir);
      snd_pcm_hw_params_get_rate_max(hw, &hi, &dir);
      throw SourceError(name + "cannot capture at " + std::to_string(capture.sample_rate_hz) +
                        " Hz (it offers " + std::to_string(lo) + "-" + std::to_string(hi) +
                        " Hz; use plughw: to resample)");
    }
    snd_pcm_uframes_t period = static_cast<snd_pcm_uframes_t>(capture.period_frames);
    snd_pcm_uframes_t buffer = static_cast<snd_pcm_uframes_t>(capture.buffer_frames);
    int dir = 0;
    if ((err = snd_pcm_hw_params_set_period_size_near(pcm_, hw, &period, &dir)) < 0) {
      throw SourceError(name + "refuses a period of " + std::to_string(capture.period_frames) +
                        " frames: " + errors.explain(err));
    }
    if ((err = snd_pcm_hw_params_set_buffer_size_near(pcm_, hw, &buffer)) < 0) {
      throw SourceError(name + "refuses a buffer of " + std::to_string(capture.buffer_frames) +
                        " frames: " + errors.explain(err));
    }
    if ((err = snd_pcm_hw_params(pcm_, hw)) < 0) {
      throw SourceError(name + "refuses the capture setup: " + errors.explain(err));
    }
    snd_pcm_hw_params_get_period_size(hw, &period, &dir);
    snd_pcm_hw_params_get_buffer_size(hw, &buffer);

    snd_pcm_sw_params_t* sw = nullptr;
    snd_pcm_sw_params_alloca(&sw);
    snd_pcm_sw_params_current(pcm_, sw);
    // Wake a poll once a period is in; the first read starts the stream (start threshold 1);
    // the stream stops (overrun) when the ring buffer is full.
    snd_pcm_sw_params_set_avail_min(pcm_, sw, period);
    snd_pcm_sw_params_set_start_threshold(pcm_, sw, 1);
    snd_pcm_sw_params_set_stop_threshold(pcm_, sw, buffer);
    // Status timestamps on CLOCK_MONOTONIC, taken with the hardware pointer (see delay()).
    snd_pcm_sw_params_set_tstamp_mode(pcm_, sw, SND_PCM_TSTAMP_ENABLE);
    snd_pcm_sw_params_set_tstamp_type(pcm_, sw, SND_PCM_TSTAMP_TYPE_MONOTONIC);
    if ((err = snd_pcm_sw_params(pcm_, sw)) < 0) {
      throw SourceError(name + "refuses the software setup: " + errors.explain(err));
    }
    if ((err = snd_pcm_prepare(pcm_)) < 0) {
      throw SourceError(name + "cannot be prepared: " + errors.explain(err));
    }
    setup_.sample_rate_hz = capture.sample_rate_hz;
    setup_.channels = channels;
    setup_.sample_bits = capture.sample_bits;
    setup_.period_frames = period;
    setup_.buffer_frames = buffer;
  }

  static int device_channels(const CaptureOptions& capture) {
    if (capture.device_channels > 0) return capture.device_channels;
    return *std::max_element(capture.channel_map.begin(), capture.channel_map.end()) + 1;
  }

  snd_pcm_t* pcm_ = nullptr;
  PcmSetup setup_;
  std::vector<pollfd> fds_;
};

// ---- option checks ---------------------------------------------------------------------------

const char* const kChannelNames[] = {"left", "right", "inner left", "inner right"};

void check_capture_options(const std::string& text, const CaptureOptions& c) {
  auto fail = [&](const std::string& why) { throw SourceError(text + ": " + why); };
  if (c.sample_rate_hz <= 0) fail("sample rate must be > 0 Hz");
  if (c.sample_bits != 16 && c.sample_bits != 32) {
    fail("sample_bits must be 16 or 32, got " + std::to_string(c.sample_bits));
  }
  if (c.channel_map.size() != 2 && c.channel_map.size() != 4) {
    fail(
        "channel map needs 2 entries (left, right) or 4 (left, right, inner left, inner right), "
        "got " +
        std::to_string(c.channel_map.size()));
  }
  if (c.device_channels < 0) fail("device_channels must be >= 0 (0: from the channel map)");
  for (std::size_t i = 0; i < c.channel_map.size(); ++i) {
    const int ch = c.channel_map[i];
    if (ch < 0) {
      fail(std::string("channel map: ") + kChannelNames[i] + " is channel " + std::to_string(ch) +
           ", must be >= 0");
    }
    if (c.device_channels > 0 && ch >= c.device_channels) {
      fail(std::string("channel map: ") + kChannelNames[i] + " is channel " + std::to_string(ch) +
           " but the device is opened with " + std::to_string(c.device_channels) + " channels (0-" +
           std::to_string(c.device_channels - 1) + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.channel_map[j] == ch) {
        fail(std::string("channel map: ") + kChannelNames[i] + " and " + kChannelNames[j] +
             " are both channel " + std::to_string(ch));
      }
    }
  }
  if (c.period_frames <= 0 || c.buffer_frames <= 0) fail("period and buffer must be > 0 frames");
  if (c.read_timeout_ms <= 0) fail("read timeout must be > 0 ms");
  if (c.xrun_log_interval_ms < 0) fail("xrun log interval must be >= 0 ms");
}

}  // namespace

// ---- the source --------------------------------------------------------------------------------

AlsaCaptureSource::AlsaCaptureSource(std::string text, std::unique_ptr<CapturePcm> pcm,
                                     const AudioSourceOptions& options, clock::Clock& clock)
    : text_(std::move(text)),
      pcm_(std::move(pcm)),
      clock_(&clock),
      capture_(options.capture),
      counters_(options.counters ? options.counters : std::make_shared<CaptureCounters>()),
      logger_(options.logger ? options.logger : spdlog::default_logger()) {
  check_capture_options(text_, capture_);
  const PcmSetup& setup = pcm_->setup();
  if (setup.sample_bits != 16 && setup.sample_bits != 32) {
    throw SourceError(text_ + ": device delivers " + std::to_string(setup.sample_bits) +
                      "-bit samples; only 16 and 32 are read");
  }
  for (std::size_t i = 0; i < capture_.channel_map.size(); ++i) {
    if (capture_.channel_map[i] >= setup.channels) {
      throw SourceError(text_ + ": channel map: " + kChannelNames[i] + " is channel " +
                        std::to_string(capture_.channel_map[i]) + " but the device has " +
                        std::to_string(setup.channels) + " channels");
    }
  }
  format_ = {setup.sample_rate_hz, static_cast<int>(capture_.channel_map.size())};
  if (options.expect_sample_rate_hz && *options.expect_sample_rate_hz != format_.sample_rate_hz) {
    throw SourceError(text_ + " captures at " + std::to_string(format_.sample_rate_hz) +
                      " Hz, expected " + std::to_string(*options.expect_sample_rate_hz) + " Hz");
  }
  if (options.expect_channels && *options.expect_channels != format_.channels) {
    throw SourceError(text_ + " delivers " + std::to_string(format_.channels) +
                      " channels (its channel map), expected " +
                      std::to_string(*options.expect_channels));
  }
}

AlsaCaptureSource::~AlsaCaptureSource() = default;

void AlsaCaptureSource::convert(std::size_t frames, std::vector<float>& out) const {
  const PcmSetup& setup = pcm_->setup();
  const auto channels = static_cast<std::size_t>(setup.channels);
  const unsigned char* base = raw_.data();
  for (std::size_t f = 0; f < frames; ++f) {
    for (const int ch : capture_.channel_map) {
      const std::size_t at = f * channels + static_cast<std::size_t>(ch);
      // Full scale is 2^(bits-1): the same normalisation as libsndfile's, so file: and alsa:
      // blocks of the same signal agree. Scaling by a power of two is exact in float.
      if (setup.sample_bits == 16) {
        std::int16_t v;
        std::memcpy(&v, base + at * 2, 2);
        out.push_back(static_cast<float>(v) * (1.0f / 32768.0f));
      } else {
        std::int32_t v;
        std::memcpy(&v, base + at * 4, 4);
        out.push_back(static_cast<float>(v) * (1.0f / 2147483648.0f));
      }
    }
  }
}

std::optional<AudioBlock> AlsaCaptureSource::read(std::size_t frames) {
  if (frames == 0) throw std::invalid_argument("AudioSource::read: frames must be > 0");
  const PcmSetup& setup = pcm_->setup();
  const std::size_t frame_bytes =
      static_cast<std::size_t>(setup.channels) * static_cast<std::size_t>(setup.sample_bits) / 8;
  const clock::Nanos timeout_ns = clock::Nanos{capture_.read_timeout_ms} * clock::kNanosPerMilli;

  AudioBlock block;
  block.format = format_;
  block.samples.reserve(frames * static_cast<std::size_t>(format_.channels));
  raw_.resize(frames * frame_bytes);
  std::size_t got = 0;
  clock::Nanos first_capture_ns = 0;
  bool gap_before = false;  // an overrun/suspend came between the last block and this one
  // The timeout counts from the last frame that came in (or from this call), across waits,
  // recoveries and empty reads alike, so nothing can make a read loop for ever.
  clock::Nanos quiet_since_ns = clock_->now_ns();
  while (got < frames) {
    const long r = pcm_->read(raw_.data(), frames - got);
    if (r > 0) {
      const auto n = static_cast<std::size_t>(r);
      if (got == 0) {
        gap_before = gap_pending_;
        gap_pending_ = false;
        // Capture time of this chunk's first frame: now, minus the age of ALSA's figure, minus
        // the frames that came in after it (delay) and the chunk itself.
        const CapturePcm::Delay d = pcm_->delay();
        first_capture_ns =
            clock_->now_ns() - d.age_ns -
            frame_offset_ns(static_cast<std::uint64_t>(d.frames) + n, setup.sample_rate_hz);
      }
      convert(n, block.samples);
      got += n;
      quiet_since_ns = clock_->now_ns();
      continue;
    }
    if (r == 0 || r == -EAGAIN) {
      const clock::Nanos waited = clock_->now_ns() - quiet_since_ns;
      const int w = waited >= timeout_ns ? 0 : pcm_->wait(timeout_ns - waited);
      if (w < 0) {
        throw SourceError(text_ + ": waiting for audio failed: " + snd_strerror(w));
      }
      if (w > 0) continue;
      if (got > 0) break;  // what came in before the device went quiet
      throw SourceError(text_ + ": no audio for " + std::to_string(capture_.read_timeout_ms) +
                        " ms (read_timeout_ms): the device stopped delivering frames");
    }
    if (r == -EPIPE || r == -ESTRPIPE) {
      recover(r);
      if (got > 0) break;  // a block never spans a gap: the frames before it make this one
      if (clock_->now_ns() - quiet_since_ns >= timeout_ns) {
        throw SourceError(text_ + ": no audio for " + std::to_string(capture_.read_timeout_ms) +
                          " ms: the device overruns or suspends as soon as it restarts");
      }
      continue;
    }
    if (r == -ENODEV) throw SourceError(text_ + ": the capture device is gone (unplugged?)");
    throw SourceError(text_ + ": read failed: " + snd_strerror(static_cast<int>(r)));
  }

  if (gap_before && started_) {
    // Frames the device captured while we were not reading (overrun, suspend): the index skips
    // them so it keeps counting captured frames. Measured on the clock, so it is accurate to
    // the timing jitter of two reads (microseconds, i.e. a frame or so).
    const clock::Nanos missing_ns = first_capture_ns - next_capture_ns_;
    const auto lost = missing_ns > 0 ? static_cast<std::uint64_t>(std::llround(
                                           static_cast<double>(missing_ns) * setup.sample_rate_hz /
                                           static_cast<double>(clock::kNanosPerSecond)))
                                     : std::uint64_t{0};
    next_frame_ += lost;
    note_gap(lost);
  }
  started_ = true;
  block.first_frame_index = next_frame_;
  block.capture_time_ns = first_capture_ns;
  next_frame_ += got;
  next_capture_ns_ = first_capture_ns + frame_offset_ns(got, setup.sample_rate_hz);
  return block;
}

void AlsaCaptureSource::recover(long error) {
  int rc = 0;
  if (error == -EPIPE) {
    counters_->xruns.fetch_add(1, std::memory_order_relaxed);
    gap_kind_ = "overrun (xrun)";
    rc = pcm_->prepare();
  } else {
    counters_->suspends.fetch_add(1, std::memory_order_relaxed);
    gap_kind_ = "suspend";
    // What snd_pcm_recover does for a suspend, but bounded by the read timeout (it would retry
    // for ever while the device sleeps), waiting a period between tries.
    const clock::Nanos deadline =
        clock_->now_ns() + clock::Nanos{capture_.read_timeout_ms} * clock::kNanosPerMilli;
    const clock::Nanos period_ns = std::max<clock::Nanos>(
        1, frame_offset_ns(pcm_->setup().period_frames, pcm_->setup().sample_rate_hz));
    while ((rc = pcm_->resume()) == -EAGAIN && clock_->now_ns() < deadline) {
      clock_->sleep_until_ns(clock_->now_ns() + period_ns);
    }
    if (rc < 0) rc = pcm_->prepare();  // resume impossible (-ENOSYS) or the device stays asleep
  }
  if (rc < 0) {
    throw SourceError(text_ + ": cannot recover from " + gap_kind_ + ": " + snd_strerror(rc));
  }
  gap_pending_ = true;
}

void AlsaCaptureSource::note_gap(std::uint64_t lost) {
  counters_->frames_lost.fetch_add(lost, std::memory_order_relaxed);
  const clock::Nanos now = clock_->now_ns();
  const clock::Nanos interval_ns =
      clock::Nanos{capture_.xrun_log_interval_ms} * clock::kNanosPerMilli;
  if (logged_once_ && now - last_log_ns_ < interval_ns) {
    ++unlogged_gaps_;
    unlogged_lost_ += lost;
    return;
  }
  const double lost_ms = static_cast<double>(lost) * 1000.0 / format_.sample_rate_hz;
  std::string since;
  if (unlogged_gaps_ > 0) {
    since = " (and " + std::to_string(unlogged_gaps_) + " more, " + std::to_string(unlogged_lost_) +
            " frames, since the last warning)";
  }
  logger_->warn("{}: {}: {} frames lost ({:.1f} ms), recovered{}; {} overruns, {} suspends so far",
                text_, gap_kind_, lost, lost_ms, since, counters_->xruns.load(),
                counters_->suspends.load());
  logged_once_ = true;
  last_log_ns_ = now;
  unlogged_gaps_ = 0;
  unlogged_lost_ = 0;
}

std::string AlsaCaptureSource::describe() const {
  const PcmSetup& setup = pcm_->setup();
  std::string map;
  for (std::size_t i = 0; i < capture_.channel_map.size(); ++i) {
    if (i > 0) map += ", ";
    map += std::string(kChannelNames[i]) + "=" + std::to_string(capture_.channel_map[i]);
  }
  return text_ + " (" + std::to_string(setup.sample_rate_hz) + " Hz, " +
         (setup.sample_bits == 32 ? "S32_LE" : "S16_LE") + ", " + std::to_string(setup.channels) +
         " device channels: " + map + "; period " + std::to_string(setup.period_frames) +
         ", buffer " + std::to_string(setup.buffer_frames) + " frames; " +
         std::to_string(counters_->xruns.load()) + " overruns, " +
         std::to_string(counters_->suspends.load()) + " suspends, " +
         std::to_string(counters_->frames_lost.load()) + " frames lost)";
}

std::unique_ptr<CapturePcm> open_alsa_pcm(const std::string& device, const std::string& text,
                                          const CaptureOptions& capture) {
  check_capture_options(text, capture);
  return std::make_unique<AlsaPcm>(device, text, capture);
}

std::unique_ptr<AudioSource> open_alsa_audio_source(const InputUri& uri,
                                                    const AudioSourceOptions& options,
                                                    clock::Clock& clock) {
  return std::make_unique<AlsaCaptureSource>(
      uri.text, open_alsa_pcm(uri.target, uri.text, options.capture), options, clock);
}

}  // namespace sigtrack::sources::details

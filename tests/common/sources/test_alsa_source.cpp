// alsa: capture. Two halves:
//  - the real alsa-lib path, without a sound card: a test asoundrc defines a capture PCM with the
//    file plugin's `infile` (over the "null" PCM), which feeds snd_pcm_readi the samples of a raw
//    file we wrote, so the channel map, the 16/32-bit conversion and the error paths are checked
//    against known samples;
//  - overruns, suspends and stalls, which no PCM without hardware produces (the file plugin over
//    "null" is always ready and never overruns: its avail is always the whole buffer and its poll
//    descriptor is /dev/full), through the CapturePcm seam with a simulated card on a ManualClock.

#include <alsa/asoundlib.h>
#include <gtest/gtest.h>
#include <spdlog/logger.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "details/alsa_capture.hpp"
#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "source_test_support.hpp"

namespace sigtrack::sources {
namespace {

using testing::TempDir;
using testing::throws_with;

constexpr int kRate = 48000;
__extension__ using Int128 = __int128;

// ---- the real ALSA path ---------------------------------------------------------------------

// Points alsa-lib at /usr/share/alsa/alsa.conf plus one test file for the scope. alsa-lib reads
// ALSA_CONFIG_PATH when it (re)loads its configuration, and reloads when the file list changes
// (checked on alsa-lib 1.2.8); freeing the cached tree as well makes that certain.
class AlsaConfigPath {
 public:
  explicit AlsaConfigPath(const std::filesystem::path& extra) {
    if (const char* old = std::getenv("ALSA_CONFIG_PATH")) previous_ = old;
    const std::string value = "/usr/share/alsa/alsa.conf:" + extra.string();
    ::setenv("ALSA_CONFIG_PATH", value.c_str(), 1);
    snd_config_update_free_global();
  }
  ~AlsaConfigPath() {
    if (previous_) {
      ::setenv("ALSA_CONFIG_PATH", previous_->c_str(), 1);
    } else {
      ::unsetenv("ALSA_CONFIG_PATH");
    }
    snd_config_update_free_global();
  }
  AlsaConfigPath(const AlsaConfigPath&) = delete;
  AlsaConfigPath& operator=(const AlsaConfigPath&) = delete;

 private:
  std::optional<std::string> previous_;
};

// Sample of device channel `c` at frame `i`, distinct per channel and frame.
using SampleFn = std::function<std::int32_t(int c, std::size_t i)>;

std::int32_t ramp16(int c, std::size_t i) {
  // A ramp per channel with its own offset and sign: any channel swap or frame slip shows.
  const auto v = static_cast<std::int32_t>((i * 7 + static_cast<std::size_t>(c) * 5003) % 60000);
  return (c % 2 == 0) ? v - 30000 : 30000 - v;
}

std::int32_t ramp32(int c, std::size_t i) {
  if (c == 2 && i == 0) return INT32_MIN;  // full scale must come back as exactly -1
  // (4 i + c) * 4096: at most 2^27, 15 significant bits, so exact in a float.
  const auto v = static_cast<std::int32_t>((i * 4 + static_cast<std::size_t>(c)) * 4096);
  return (c % 2 == 0) ? v : -v;
}

// Interleaved little-endian raw samples, as the file plugin's infile wants them.
void write_raw(const std::filesystem::path& path, int channels, int bits, std::size_t frames,
               const SampleFn& sample) {
  std::ofstream out(path, std::ios::binary);
  for (std::size_t i = 0; i < frames; ++i) {
    for (int c = 0; c < channels; ++c) {
      const std::int32_t v = sample(c, i);
      if (bits == 16) {
        const auto s = static_cast<std::int16_t>(v);
        out.write(reinterpret_cast<const char*>(&s), 2);  // x86-64 is little-endian
      } else {
        out.write(reinterpret_cast<const char*>(&v), 4);
      }
    }
  }
}

// A capture PCM named `name` that reads `raw` (alsa-lib's file plugin over the null PCM).
std::string file_pcm(const std::string& name, const std::filesystem::path& raw) {
  return "pcm." + name + " {\n  type file\n  slave.pcm \"null\"\n  file \"/dev/null\"\n" +
         "  infile \"" + raw.string() + "\"\n  format \"raw\"\n}\n";
}

// Writes a raw file of `frames` frames into `dir` and an asoundrc defining pcm.sigtrack_test_mics
// over it; returns the asoundrc.
std::filesystem::path write_file_pcm(const TempDir& dir, int channels, int bits, std::size_t frames,
                                     const SampleFn& sample) {
  write_raw(dir / "mics.raw", channels, bits, frames, sample);
  return dir.write("asoundrc", file_pcm("sigtrack_test_mics", dir / "mics.raw"));
}

struct FilePcmFixture {
  FilePcmFixture(int channels, int bits, std::size_t frames, const SampleFn& sample)
      : dir("alsa"), config(write_file_pcm(dir, channels, bits, frames, sample)) {}
  TempDir dir;
  AlsaConfigPath config;
};

std::unique_ptr<AudioSource> open_alsa(const std::string& uri, const AudioSourceOptions& options,
                                       clock::Clock& clock) {
  return details::open_alsa_audio_source(parse_input_uri(uri), options, clock);
}

AudioSourceOptions capture_options(int bits, std::vector<int> map, int device_channels = 0) {
  AudioSourceOptions o;
  o.capture.sample_bits = bits;
  o.capture.channel_map = std::move(map);
  o.capture.device_channels = device_channels;
  return o;
}

// The file plugin feeds whatever the raw file holds; reading past its end gives stale buffer
// contents (alsa-lib 1.2.8), so every test reads less than it wrote.
TEST(AlsaSource, Reads16BitSamplesThroughTheChannelMap) {
  constexpr std::size_t kFrames = 4800;
  FilePcmFixture pcm(4, 16, kFrames, ramp16);
  clock::ManualClock clock(5 * clock::kNanosPerSecond);
  // Left ear on device channel 3, right ear on 1 (a board wired "backwards").
  const auto source = open_alsa("alsa:sigtrack_test_mics", capture_options(16, {3, 1}, 4), clock);
  EXPECT_EQ(source->format(), (AudioFormat{kRate, 2}));

  std::size_t frame = 0;
  for (const std::size_t n : {480u, 2000u, 7u}) {  // more than a period at once, and odd sizes
    const auto block = source->read(n);
    ASSERT_TRUE(block);
    ASSERT_EQ(block->frames(), n);
    EXPECT_EQ(block->first_frame_index, frame);
    EXPECT_EQ(block->format, (AudioFormat{kRate, 2}));
    for (std::size_t f = 0; f < n; ++f) {
      // Integer / 2^15 is exact in float: compare exactly.
      ASSERT_EQ(block->samples[2 * f], static_cast<float>(ramp16(3, frame + f)) / 32768.0f)
          << "left, frame " << frame + f;
      ASSERT_EQ(block->samples[2 * f + 1], static_cast<float>(ramp16(1, frame + f)) / 32768.0f)
          << "right, frame " << frame + f;
    }
    frame += n;
  }
}

TEST(AlsaSource, Reads32BitSamplesFromFourMicrophones) {
  constexpr std::size_t kFrames = 4000;
  FilePcmFixture pcm(4, 32, kFrames, ramp32);
  clock::ManualClock clock;
  // Ears on 2 and 3, the inner (body) microphones on 0 and 1.
  const auto source =
      open_alsa("alsa:sigtrack_test_mics", capture_options(32, {2, 3, 0, 1}), clock);
  EXPECT_EQ(source->format(), (AudioFormat{kRate, 4}));
  const int map[4] = {2, 3, 0, 1};
  std::size_t frame = 0;
  for (int b = 0; b < 3; ++b) {
    const auto block = source->read(960);
    ASSERT_TRUE(block);
    ASSERT_EQ(block->frames(), 960u);
    EXPECT_EQ(block->first_frame_index, frame);
    for (std::size_t f = 0; f < 960; ++f) {
      for (int k = 0; k < 4; ++k) {
        const double expected = static_cast<double>(ramp32(map[k], frame + f)) / 2147483648.0;
        ASSERT_EQ(block->samples[4 * f + static_cast<std::size_t>(k)], static_cast<float>(expected))
            << "output channel " << k << ", frame " << frame + f;
      }
    }
    frame += 960;
  }
  // Our own check of the full-scale sample: INT32_MIN is -1 exactly.
  const auto again = open_alsa("alsa:sigtrack_test_mics", capture_options(32, {2, 3}), clock);
  EXPECT_EQ(again->read(1)->samples[0], -1.0f);
}

TEST(AlsaSource, CaptureTimesAreTheClockMinusWhatIsStillBuffered) {
  FilePcmFixture pcm(2, 16, 4800, ramp16);
  const clock::Nanos t0 = 100 * clock::kNanosPerSecond;
  clock::ManualClock clock(t0);
  const auto source = open_alsa("alsa:sigtrack_test_mics", capture_options(16, {0, 1}), clock);
  // The null PCM reports no frames in flight (delay 0), so a block's first frame was captured
  // one block before the read. Tolerance 1 ms: the age of ALSA's status timestamp, which is real
  // time (microseconds here) that the ManualClock does not see.
  const clock::Nanos tolerance = clock::kNanosPerMilli;
  const auto first = source->read(480);  // 10 ms
  EXPECT_NEAR(static_cast<double>(first->capture_time_ns),
              static_cast<double>(t0 - 10 * clock::kNanosPerMilli), tolerance);
  clock.advance_ns(10 * clock::kNanosPerMilli);
  const auto second = source->read(960);  // 20 ms
  EXPECT_NEAR(static_cast<double>(second->capture_time_ns),
              static_cast<double>(t0 - 10 * clock::kNanosPerMilli), tolerance);
  EXPECT_EQ(second->first_frame_index, 480u);
}

TEST(AlsaSource, DescribeSaysWhatTheDeviceTook) {
  FilePcmFixture pcm(4, 16, 1000, ramp16);
  clock::ManualClock clock;
  const auto source = open_alsa("alsa:sigtrack_test_mics", capture_options(16, {3, 1}, 4), clock);
  const std::string text = source->describe();
  for (const char* part : {"alsa:sigtrack_test_mics (48000 Hz", "S16_LE", "4 device channels",
                           "left=3, right=1", "period 480", "buffer 9600", "0 overruns"}) {
    EXPECT_NE(text.find(part), std::string::npos) << part << " missing from: " << text;
  }
}

TEST(AlsaSource, AMissingDeviceFailsQuicklyNamingItAndWhatAlsaSaid) {
  TempDir dir("alsa");
  AlsaConfigPath config(dir.write("asoundrc", "# nothing defined\n"));
  clock::ManualClock clock;
  const auto started = std::chrono::steady_clock::now();
  EXPECT_TRUE(throws_with<SourceError>([&] { open_alsa("alsa:sigtrack_no_such_pcm", {}, clock); },
                                       "cannot open ALSA capture device 'sigtrack_no_such_pcm'"));
  EXPECT_TRUE(throws_with<SourceError>([&] { open_alsa("alsa:sigtrack_no_such_pcm", {}, clock); },
                                       "Unknown PCM sigtrack_no_such_pcm"));
  // No sound card on this machine: a hw: device names the card it cannot find.
  EXPECT_TRUE(throws_with<SourceError>([&] { open_alsa("alsa:hw:7,0", {}, clock); },
                                       "'hw:7,0': Cannot get card index for 7"));
  // Generous (alsa-lib parses its whole configuration each time): what matters is no hang.
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(5));
}

TEST(AlsaSource, BadOptionsAreRefusedBeforeTheDeviceIsOpened) {
  FilePcmFixture pcm(2, 16, 1000, ramp16);
  clock::ManualClock clock;
  auto open_with = [&](const AudioSourceOptions& o) {
    return [&clock, o] { open_alsa("alsa:sigtrack_test_mics", o, clock); };
  };
  EXPECT_TRUE(throws_with<SourceError>(open_with(capture_options(24, {0, 1})),
                                       "sample_bits must be 16 or 32, got 24"));
  EXPECT_TRUE(throws_with<SourceError>(open_with(capture_options(16, {0, 1, 2})),
                                       "channel map needs 2 entries"));
  EXPECT_TRUE(throws_with<SourceError>(open_with(capture_options(16, {1, 1})),
                                       "right and left are both channel 1"));
  EXPECT_TRUE(throws_with<SourceError>(
      open_with(capture_options(16, {0, 2}, 2)),
      "right is channel 2 but the device is opened with 2 channels (0-1)"));
  auto expecting = capture_options(16, {0, 1, 2, 3});
  expecting.expect_channels = 2;
  EXPECT_TRUE(throws_with<SourceError>(open_with(expecting),
                                       "delivers 4 channels (its channel map), expected 2"));
  auto rate = capture_options(16, {0, 1});
  rate.expect_sample_rate_hz = 44100;
  EXPECT_TRUE(throws_with<SourceError>(open_with(rate), "captures at 48000 Hz, expected 44100"));
  auto timeout = capture_options(16, {0, 1});
  timeout.capture.read_timeout_ms = 0;
  EXPECT_TRUE(throws_with<SourceError>(open_with(timeout), "read timeout must be > 0 ms"));
}

// alsa: is a built-in backend (like file:): open_audio_source() reaches the code above.
TEST(AlsaSource, IsTheBuiltInBackendForAlsaUris) {
  FilePcmFixture pcm(2, 16, 1000, ramp16);
  clock::ManualClock clock;
  ASSERT_TRUE(has_audio_backend(InputUri::Scheme::kAlsa));
  const auto source = open_audio_source(parse_input_uri("alsa:sigtrack_test_mics"),
                                        capture_options(16, {1, 0}), clock);
  const auto block = source->read(10);
  ASSERT_TRUE(block);
  EXPECT_EQ(block->samples[0], static_cast<float>(ramp16(1, 0)) / 32768.0f);
  EXPECT_EQ(block->samples[1], static_cast<float>(ramp16(0, 0)) / 32768.0f);
}

// ---- the shipped dsnoop configuration ---------------------------------------------------------

// The repository's file (a compile definition, so the test also runs outside ctest).
std::filesystem::path shipped_dsnoop() { return SIGTRACK_ALSA_DSNOOP_CONFIG; }

std::string config_string(snd_config_t* top, const char* key) {
  snd_config_t* node = nullptr;
  if (snd_config_search(top, key, &node) < 0) return "<missing>";
  char* text = nullptr;
  if (snd_config_get_ascii(node, &text) < 0) return "<not a value>";
  std::string out(text);
  std::free(text);
  return out;
}

TEST(AlsaDsnoopConfig, ParsesAndSharesOneDeviceAt48kHz16Bit) {
  const auto path = shipped_dsnoop();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  snd_config_t* top = nullptr;
  ASSERT_EQ(snd_config_top(&top), 0);
  snd_input_t* in = nullptr;
  ASSERT_EQ(snd_input_stdio_open(&in, path.c_str(), "r"), 0);
  const int err = snd_config_load(top, in);
  snd_input_close(in);
  ASSERT_EQ(err, 0) << "alsa-lib cannot parse " << path << ": " << snd_strerror(err);
  EXPECT_EQ(config_string(top, "pcm.sigtrack_mics.type"), "dsnoop");
  EXPECT_EQ(config_string(top, "pcm.sigtrack_mics.slave.rate"), "48000");
  EXPECT_EQ(config_string(top, "pcm.sigtrack_mics.slave.format"), "$FORMAT");
  EXPECT_EQ(config_string(top, "pcm.sigtrack_mics.@args.FORMAT.default"), "S16_LE");
  EXPECT_EQ(config_string(top, "pcm.sigtrack_mics.ipc_key_add_uid"), "false");
  EXPECT_EQ(config_string(top, "pcm.sigtrack_mics.slave.pcm.type"), "hw");
  snd_config_delete(top);
}

// dsnoop runs only over a hw: slave (alsa-lib refuses a file-plugin slave: "Invalid type 'null'
// for slave PCM"), and this machine has no card, so the furthest an open can get is the card:
// which shows the PCM is defined and its CARD argument reaches the hw slave.
TEST(AlsaDsnoopConfig, OpeningItReachesTheCardItNames) {
  AlsaConfigPath config(shipped_dsnoop());
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>([&] { open_alsa("alsa:sigtrack_mics:CARD=7", {}, clock); },
                                       "Cannot get card index for 7"));
  EXPECT_TRUE(throws_with<SourceError>([&] { open_alsa("alsa:sigtrack_mics:3,1", {}, clock); },
                                       "Cannot get card index for 3"));
  ::setenv("SIGTRACK_ALSA_CARD", "5", 1);
  EXPECT_TRUE(throws_with<SourceError>([&] { open_alsa("alsa:sigtrack_mics", {}, clock); },
                                       "Cannot get card index for 5"));
  ::unsetenv("SIGTRACK_ALSA_CARD");
}

// ---- overruns, suspends and stalls: a simulated card --------------------------------------------

// A card on a ManualClock. Frame I of the card's own count is complete at t_first + (I+1)/rate,
// where t_first is the first start, and every sample of it holds 4 I + channel (32-bit; exact in
// a float below 2^24), so a test reads off which frame a block really starts with. Like a card
// it stops when its ring buffer is full (overrun), keeps nothing across prepare, and after a
// restart goes on counting frames by time. Scripted: stalls, suspends, forced overruns, errors.
class SimulatedCard final : public details::CapturePcm {
 public:
  explicit SimulatedCard(clock::ManualClock& clock) : clock_(clock) {
    setup_ = {kRate, 2, 32, 480, 4800};
  }

  const details::PcmSetup& setup() const override { return setup_; }

  long read(void* interleaved, std::size_t frames) override {
    ++reads;
    if (read_error) return *read_error;
    if (suspended_) return -ESTRPIPE;
    if (state_ == State::kXrun) return -EPIPE;
    if (state_ == State::kPrepared) start();
    update();
    if (state_ == State::kXrun) return -EPIPE;
    if (force_xrun_at && appl_ >= *force_xrun_at) {
      force_xrun_at.reset();
      state_ = State::kXrun;
      return -EPIPE;
    }
    std::uint64_t n = std::min<std::uint64_t>(captured_ - appl_, frames);
    if (force_xrun_at) n = std::min<std::uint64_t>(n, *force_xrun_at - appl_);
    if (n == 0) return -EAGAIN;
    auto* out = static_cast<std::int32_t*>(interleaved);
    for (std::uint64_t f = 0; f < n; ++f) {
      for (int c = 0; c < 2; ++c) {
        *out++ = static_cast<std::int32_t>(4 * (base_ + appl_ + f) + static_cast<std::uint64_t>(c));
      }
    }
    appl_ += n;
    return static_cast<long>(n);
  }

  int wait(clock::Nanos timeout_ns) override {
    ++waits;
    if (suspended_ || state_ == State::kXrun) return 1;  // POLLERR
    if (state_ == State::kRunning) {
      // Wakes when a period more than what was read is complete (avail_min), or what is left
      // before a stall.
      std::uint64_t need = base_ + appl_ + setup_.period_frames;
      if (stall_after) need = std::min(need, *stall_after);
      if (need > base_ + appl_) {
        const clock::Nanos ready = t_first_ + ceil_offset_ns(need);
        if (ready <= clock_.now_ns() + timeout_ns) {
          clock_.sleep_until_ns(ready);
          return 1;
        }
      }
    }
    clock_.advance_ns(timeout_ns);  // a prepared stream or a stalled card never wakes a poll
    return 0;
  }

  int prepare() override {
    ++prepares;
    clock_.advance_ns(prepare_cost_ns);
    if (prepare_error) return *prepare_error;
    state_ = State::kPrepared;
    suspended_ = false;
    return 0;
  }

  int resume() override {
    ++resumes;
    int rc = resume_results.empty() ? 0 : resume_results.front();
    if (!resume_results.empty()) resume_results.pop_front();
    if (rc == 0) {
      suspended_ = false;
      state_ = State::kPrepared;  // simplification: a resumed card restarts on the next read
    }
    return rc;
  }

  Delay delay() override {
    update();
    return {static_cast<long>(captured_ - appl_), 0};
  }

  // Test controls.
  void suspend() { suspended_ = true; }
  // Card frame index that frame `appl` of the current run has.
  std::uint64_t card_index_of_next() const { return base_ + appl_; }
  clock::Nanos t_first() const { return t_first_; }

  std::optional<long> read_error;
  std::optional<int> prepare_error;
  std::optional<std::uint64_t> force_xrun_at;  // frames into the current run
  std::optional<std::uint64_t> stall_after;    // no card frame from this index on
  std::deque<int> resume_results;
  clock::Nanos prepare_cost_ns = 0;
  int reads = 0, waits = 0, prepares = 0, resumes = 0;

 private:
  enum class State { kPrepared, kRunning, kXrun };

  std::uint64_t elapsed_frames() const {
    return static_cast<std::uint64_t>((static_cast<Int128>(clock_.now_ns() - t_first_) * kRate) /
                                      clock::kNanosPerSecond);
  }
  void start() {
    if (!started_once_) {
      started_once_ = true;
      t_first_ = clock_.now_ns();
    }
    base_ = elapsed_frames();
    appl_ = 0;
    captured_ = 0;
    state_ = State::kRunning;
  }
  static clock::Nanos ceil_offset_ns(std::uint64_t frames) {
    return static_cast<clock::Nanos>(
        (static_cast<Int128>(frames) * clock::kNanosPerSecond + kRate - 1) / kRate);
  }
  void update() {
    if (state_ != State::kRunning) return;
    std::uint64_t card_frames = elapsed_frames();
    if (stall_after) card_frames = std::min(card_frames, std::max(*stall_after, base_));
    captured_ = card_frames - base_;
    if (captured_ - appl_ > setup_.buffer_frames) state_ = State::kXrun;  // stop threshold
  }

  clock::ManualClock& clock_;
  details::PcmSetup setup_;
  State state_ = State::kPrepared;
  bool suspended_ = false;
  bool started_once_ = false;
  clock::Nanos t_first_ = 0;
  std::uint64_t base_ = 0, appl_ = 0, captured_ = 0;
};

// The card frame a sample of output channel 0 holds.
std::uint64_t card_frame(float sample) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(sample) * 2147483648.0)) / 4;
}

struct SimulatedCapture {
  explicit SimulatedCapture(std::function<void(AudioSourceOptions&)> tweak = {})
      : clock(7 * clock::kNanosPerSecond),
        sink(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(64)),
        counters(std::make_shared<CaptureCounters>()) {
    auto card_owner = std::make_unique<SimulatedCard>(clock);
    card = card_owner.get();
    AudioSourceOptions o;
    o.capture.sample_bits = 32;
    o.counters = counters;
    o.logger = std::make_shared<spdlog::logger>("alsa-test", sink);
    if (tweak) tweak(o);
    source = std::make_unique<details::AlsaCaptureSource>("alsa:simulated", std::move(card_owner),
                                                          o, clock);
  }
  std::vector<std::string> warnings() const { return sink->last_formatted(); }

  clock::ManualClock clock;
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink;
  std::shared_ptr<CaptureCounters> counters;
  SimulatedCard* card = nullptr;
  std::unique_ptr<details::AlsaCaptureSource> source;
};

// One card frame lasts 1/48000 s; our capture-time and lost-frame figures are estimates from
// when reads happen, so they may be one frame off (the simulated card, like a real one, only
// reports whole frames).
constexpr double kOneFrameNs = 1e9 / kRate;

void expect_block_is_true(const AudioBlock& block, const SimulatedCard& card) {
  const std::uint64_t truth = card_frame(block.samples[0]);
  EXPECT_NEAR(static_cast<double>(block.first_frame_index), static_cast<double>(truth), 1.0);
  EXPECT_NEAR(static_cast<double>(block.capture_time_ns),
              static_cast<double>(card.t_first() + frame_offset_ns(truth, kRate)), kOneFrameNs);
}

TEST(AlsaRecovery, NormalReadsKeepTheCardsFrameCountAndTimes) {
  SimulatedCapture cap;
  std::uint64_t expected = 0;
  for (int i = 0; i < 5; ++i) {
    const auto block = cap.source->read(1440);  // 30 ms, sig-sound's cycle
    ASSERT_TRUE(block);
    ASSERT_EQ(block->frames(), 1440u);
    EXPECT_EQ(block->first_frame_index, expected);
    expect_block_is_true(*block, *cap.card);
    // Frames inside the block are contiguous card frames.
    EXPECT_EQ(card_frame(block->samples[2 * 1439]), card_frame(block->samples[0]) + 1439);
    expected += 1440;
  }
  EXPECT_EQ(cap.counters->xruns.load(), 0u);
  EXPECT_TRUE(cap.warnings().empty());
}

TEST(AlsaRecovery, AnOverrunIsRecoveredAndTheFrameIndexSkipsTheLostFrames) {
  SimulatedCapture cap;
  ASSERT_TRUE(cap.source->read(1440));
  ASSERT_TRUE(cap.source->read(1440));
  // The node stalls for half a second: five times the card's 100 ms buffer.
  cap.clock.advance_ns(500 * clock::kNanosPerMilli);
  const auto block = cap.source->read(1440);
  ASSERT_TRUE(block);
  EXPECT_EQ(cap.counters->xruns.load(), 1u);
  EXPECT_EQ(cap.card->prepares, 1);
  const std::uint64_t truth = card_frame(block->samples[0]);
  EXPECT_GT(truth, 2880u + 24000u - 1) << "the card restarted after the stall";
  expect_block_is_true(*block, *cap.card);
  EXPECT_EQ(cap.counters->frames_lost.load(), block->first_frame_index - 2880);
  // The next block follows on without a jump.
  const auto next = cap.source->read(480);
  EXPECT_EQ(next->first_frame_index, block->first_frame_index + 1440);
  expect_block_is_true(*next, *cap.card);

  const auto logged = cap.warnings();
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_NE(logged[0].find("alsa:simulated: overrun (xrun): "), std::string::npos) << logged[0];
  EXPECT_NE(logged[0].find(std::to_string(cap.counters->frames_lost.load()) + " frames lost"),
            std::string::npos)
      << logged[0];
  EXPECT_NE(cap.source->describe().find("1 overruns"), std::string::npos);
}

TEST(AlsaRecovery, ABlockNeverSpansAGap) {
  SimulatedCapture cap;
  ASSERT_TRUE(cap.source->read(480));
  cap.card->force_xrun_at = 700;  // 220 frames into the next block
  const auto short_block = cap.source->read(1440);
  ASSERT_TRUE(short_block);
  EXPECT_EQ(short_block->frames(), 220u) << "the frames before the overrun, alone";
  EXPECT_EQ(short_block->first_frame_index, 480u);
  const auto after = cap.source->read(1440);
  ASSERT_TRUE(after);
  EXPECT_EQ(cap.counters->xruns.load(), 1u);
  expect_block_is_true(*after, *cap.card);
  EXPECT_GT(after->first_frame_index, 700u) << "what the card held when it was reset is lost";
}

TEST(AlsaRecovery, ASuspendIsResumedWhenTheDeviceWakes) {
  SimulatedCapture cap;
  ASSERT_TRUE(cap.source->read(960));
  cap.card->suspend();
  cap.clock.advance_ns(2 * clock::kNanosPerSecond);
  cap.card->resume_results = {-EAGAIN, -EAGAIN, 0};
  const clock::Nanos before = cap.clock.now_ns();
  const auto block = cap.source->read(960);
  ASSERT_TRUE(block);
  EXPECT_EQ(cap.counters->suspends.load(), 1u);
  EXPECT_EQ(cap.card->resumes, 3);
  EXPECT_EQ(cap.card->prepares, 0) << "resumed, not prepared";
  // Two "not yet" answers, a period (10 ms) apart.
  EXPECT_GE(cap.clock.now_ns() - before, 20 * clock::kNanosPerMilli);
  expect_block_is_true(*block, *cap.card);
  EXPECT_GT(block->first_frame_index, 960u + 2u * kRate - 1u);
}

TEST(AlsaRecovery, ASuspendTheDeviceCannotResumeFromIsPrepared) {
  SimulatedCapture cap;
  ASSERT_TRUE(cap.source->read(960));
  cap.card->suspend();
  cap.card->resume_results = {-ENOSYS};
  const auto block = cap.source->read(960);
  ASSERT_TRUE(block);
  EXPECT_EQ(cap.card->prepares, 1);
  EXPECT_EQ(cap.counters->suspends.load(), 1u);
  expect_block_is_true(*block, *cap.card);
}

TEST(AlsaRecovery, WarningsAreRateLimitedAndSummed) {
  SimulatedCapture cap([](AudioSourceOptions& o) { o.capture.xrun_log_interval_ms = 100; });
  ASSERT_TRUE(cap.source->read(480));
  for (int i = 0; i < 5; ++i) {  // five overruns, 10 ms apart (a block each)
    cap.card->force_xrun_at = 0;
    ASSERT_TRUE(cap.source->read(480));
  }
  EXPECT_EQ(cap.counters->xruns.load(), 5u);
  EXPECT_EQ(cap.warnings().size(), 1u) << "the first, then quiet for 100 ms";
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(cap.source->read(480));  // 100 ms without trouble
  cap.card->force_xrun_at = 0;
  ASSERT_TRUE(cap.source->read(480));
  const auto logged = cap.warnings();
  ASSERT_EQ(logged.size(), 2u);
  EXPECT_NE(logged[1].find("(and 4 more, "), std::string::npos) << logged[1];
  EXPECT_NE(logged[1].find("6 overruns"), std::string::npos) << logged[1];
}

TEST(AlsaRecovery, AStalledDeviceTimesOutInsteadOfHanging) {
  SimulatedCapture cap([](AudioSourceOptions& o) { o.capture.read_timeout_ms = 250; });
  cap.card->stall_after = 1000;
  const auto first = cap.source->read(960);
  ASSERT_TRUE(first);
  // 40 frames are there, then nothing: the block comes back short after the timeout...
  const clock::Nanos before = cap.clock.now_ns();
  const auto partial = cap.source->read(960);
  ASSERT_TRUE(partial);
  EXPECT_EQ(partial->frames(), 40u);
  // ...and a read that gets nothing gives up after the timeout, not never.
  const clock::Nanos before_empty = cap.clock.now_ns();
  EXPECT_TRUE(throws_with<SourceError>([&] { cap.source->read(960); },
                                       "alsa:simulated: no audio for 250 ms"));
  EXPECT_EQ(cap.clock.now_ns() - before_empty, 250 * clock::kNanosPerMilli);
  EXPECT_GE(before_empty - before, 250 * clock::kNanosPerMilli);
}

TEST(AlsaRecovery, AnOverrunStormEndsInAnError) {
  SimulatedCapture cap([](AudioSourceOptions& o) { o.capture.read_timeout_ms = 100; });
  ASSERT_TRUE(cap.source->read(480));
  cap.card->read_error = -EPIPE;                      // every read overruns at once
  cap.card->prepare_cost_ns = clock::kNanosPerMilli;  // a prepare is not free in real time
  EXPECT_TRUE(throws_with<SourceError>([&] { cap.source->read(480); },
                                       "overruns or suspends as soon as it restarts"));
  EXPECT_LE(cap.card->prepares, 101);
}

TEST(AlsaRecovery, ErrorsItCannotRecoverFromAreSourceErrors) {
  {
    SimulatedCapture cap;
    ASSERT_TRUE(cap.source->read(480));
    cap.card->force_xrun_at = 480;
    cap.card->prepare_error = -ENODEV;
    EXPECT_TRUE(throws_with<SourceError>([&] { cap.source->read(480); },
                                         "cannot recover from overrun (xrun): No such device"));
  }
  {
    SimulatedCapture cap;
    cap.card->read_error = -ENODEV;
    EXPECT_TRUE(throws_with<SourceError>([&] { cap.source->read(480); },
                                         "alsa:simulated: the capture device is gone"));
  }
  {
    SimulatedCapture cap;
    cap.card->read_error = -EIO;
    EXPECT_TRUE(throws_with<SourceError>([&] { cap.source->read(480); },
                                         "alsa:simulated: read failed: Input/output error"));
  }
  {
    SimulatedCapture cap;
    EXPECT_THROW(cap.source->read(0), std::invalid_argument);
  }
}

}  // namespace
}  // namespace sigtrack::sources

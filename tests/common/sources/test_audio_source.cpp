#include <gtest/gtest.h>
#include <sndfile.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "source_test_support.hpp"

namespace sigtrack::sources {
namespace {

using testing::have_debian_file;
using testing::TempDir;
using testing::throws_with;

const std::filesystem::path kFrontCenter = testing::kAlsaSounds / "Front_Center.wav";

// Nanoseconds of frame `i` at `rate`, the test's own way (128-bit product, then floor).
__extension__ using Uint128 = unsigned __int128;
clock::Nanos expected_offset_ns(std::uint64_t i, int rate) {
  return static_cast<clock::Nanos>(static_cast<Uint128>(i) * 1'000'000'000u /
                                   static_cast<unsigned>(rate));
}

AudioSourceOptions paced(Pace pace) {
  AudioSourceOptions options;
  options.pace = pace;
  return options;
}

AudioSourceOptions expecting(std::optional<int> rate_hz, std::optional<int> channels) {
  AudioSourceOptions options;
  options.expect_sample_rate_hz = rate_hz;
  options.expect_channels = channels;
  return options;
}

// The facts of a PCM WAV, read from its RIFF chunks without libsndfile, to check libsndfile's
// answers against.
struct WavFacts {
  int format_tag = 0, channels = 0, sample_rate_hz = 0, bits = 0;
  std::vector<std::int16_t> samples;  // 16-bit files only
};

std::uint32_t le32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);  // x86-64 is little-endian, as RIFF is
  return v;
}
std::uint16_t le16(const char* p) {
  std::uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

WavFacts read_wav_facts(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  WavFacts facts;
  if (bytes.size() < 12 || bytes.compare(0, 4, "RIFF") != 0 || bytes.compare(8, 4, "WAVE") != 0) {
    ADD_FAILURE() << path << " is not a RIFF WAVE file";
    return facts;
  }
  for (std::size_t at = 12; at + 8 <= bytes.size();) {
    const std::string id = bytes.substr(at, 4);
    const std::uint32_t size = le32(&bytes[at + 4]);
    const char* body = &bytes[at + 8];
    if (id == "fmt ") {
      facts.format_tag = le16(body);
      facts.channels = le16(body + 2);
      facts.sample_rate_hz = static_cast<int>(le32(body + 4));
      facts.bits = le16(body + 14);
    } else if (id == "data" && facts.bits == 16) {
      const std::size_t n = std::min<std::size_t>(size, bytes.size() - at - 8) / 2;
      facts.samples.resize(n);
      std::memcpy(facts.samples.data(), body, n * 2);
    }
    at += 8 + size + (size & 1);
  }
  return facts;
}

std::unique_ptr<AudioSource> open_path(const std::filesystem::path& path, clock::Clock& clock,
                                       AudioSourceOptions options = {}) {
  return open_audio_source(parse_input_uri("file:" + path.string()), options, clock);
}

// Writes `frames` of interleaved int32 samples (libsndfile keeps the top bits the format holds).
void write_int_file(const std::filesystem::path& path, int format, int rate, int channels,
                    const std::vector<int>& samples) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  const auto frames = static_cast<sf_count_t>(samples.size() / static_cast<std::size_t>(channels));
  EXPECT_EQ(sf_writef_int(f, samples.data(), frames), frames);
  sf_close(f);
}

void write_float_file(const std::filesystem::path& path, int rate, int channels,
                      const std::vector<float>& samples) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  const auto frames = static_cast<sf_count_t>(samples.size() / static_cast<std::size_t>(channels));
  EXPECT_EQ(sf_writef_float(f, samples.data(), frames), frames);
  sf_close(f);
}

// A 2-channel 48 kHz test signal: 440 Hz on the left, 1 kHz on the right, as 16-bit values
// shifted into int32 (so every bit depth holds them exactly), plus both full-scale extremes.
std::vector<int> stereo_sine_int(std::size_t frames, int bits) {
  std::vector<int> s;
  const double full = std::ldexp(1.0, bits - 1) - 1.0;
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / 48000.0;
    for (double hz : {440.0, 1000.0}) {
      const auto v = static_cast<std::int64_t>(
          std::lround(0.7 * full * std::sin(2 * std::numbers::pi * hz * t)));
      s.push_back(static_cast<int>(v * (std::int64_t{1} << (32 - bits))));
    }
  }
  s[0] = std::numeric_limits<int>::min();  // -1.0 exactly after normalisation
  s[1] = static_cast<int>((std::int64_t{1} << 31) - (std::int64_t{1} << (32 - bits)));  // largest
  return s;
}

// What libsndfile's float read of an integer sample should give: the value over 2^31 (exact for
// 16/24-bit; a 32-bit value is first rounded to float, which the expression does too).
float normalised(int v) { return static_cast<float>(v) / 2147483648.0f; }

std::vector<AudioBlock> read_all(AudioSource& source, std::size_t frames_per_block) {
  std::vector<AudioBlock> blocks;
  while (auto b = source.read(frames_per_block)) blocks.push_back(std::move(*b));
  return blocks;
}

TEST(FrameOffset, IsFrameOverRateTruncatedWithoutOverflow) {
  EXPECT_EQ(frame_offset_ns(0, 48000), 0);
  EXPECT_EQ(frame_offset_ns(48000, 48000), 1'000'000'000);
  EXPECT_EQ(frame_offset_ns(480, 48000), 10'000'000);
  EXPECT_EQ(frame_offset_ns(1, 44100), 22675);  // 22675.73 ns
  EXPECT_EQ(frame_offset_ns(1, 48000), 20833);  // 20833.33 ns
  // 2^40 frames (8 months at 48 kHz): frame * 1e9 would overflow 64 bits.
  const std::uint64_t big = std::uint64_t{1} << 40;
  EXPECT_EQ(frame_offset_ns(big, 48000), expected_offset_ns(big, 48000));
  EXPECT_THROW(frame_offset_ns(1, 0), std::invalid_argument);
}

TEST(SndfileAudioSource, FrontCenterMatchesItsOwnWavHeaderAndSamples) {
  ASSERT_TRUE(have_debian_file(kFrontCenter, "alsa-utils"));
  const auto facts = read_wav_facts(kFrontCenter);
  ASSERT_EQ(facts.format_tag, 1);  // PCM
  ASSERT_EQ(facts.bits, 16);
  // DATA.md: 48 kHz mono, about 1.4 s.
  ASSERT_EQ(facts.sample_rate_hz, 48000);
  ASSERT_EQ(facts.channels, 1);
  ASSERT_GT(facts.samples.size(), 48000u);

  clock::ManualClock clock;
  const auto source = open_audio_source(parse_input_uri(kFrontCenter.string()), {}, clock);
  EXPECT_EQ(source->format(), (AudioFormat{48000, 1}));
  EXPECT_NE(source->describe().find("48000 Hz"), std::string::npos) << source->describe();

  const auto blocks = read_all(*source, 480);
  std::uint64_t frames = 0;
  for (const auto& b : blocks) {
    ASSERT_EQ(b.first_frame_index, frames);
    ASSERT_EQ(b.capture_time_ns, expected_offset_ns(frames, 48000));
    ASSERT_EQ(b.format, (AudioFormat{48000, 1}));
    for (std::size_t k = 0; k < b.samples.size(); ++k) {
      ASSERT_EQ(b.samples[k], static_cast<float>(facts.samples[frames + k]) / 32768.0f)
          << "frame " << frames + k;
    }
    frames += b.frames();
  }
  EXPECT_EQ(frames, facts.samples.size());
  // Blocks are full except the last; 480 frames at 48 kHz are 10 ms apart.
  ASSERT_GE(blocks.size(), 2u);
  EXPECT_EQ(blocks[1].capture_time_ns - blocks[0].capture_time_ns, 10'000'000);
  EXPECT_FALSE(source->read(480)) << "end of stream stays the end";
}

struct FormatCase {
  const char* name;
  int format;
  int bits;
};

class SndfileFormats : public ::testing::TestWithParam<FormatCase> {};

TEST_P(SndfileFormats, WrittenStereoSineReadsBackExactly) {
  const auto& c = GetParam();
  TempDir dir;
  const auto path = dir / (std::string("sine.") +
                           ((c.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC ? "flac" : "wav"));
  const auto written = stereo_sine_int(4000, c.bits);
  write_int_file(path, c.format, 48000, 2, written);

  clock::ManualClock clock;
  const auto source = open_path(path, clock);
  EXPECT_EQ(source->format(), (AudioFormat{48000, 2}));
  // 1000-frame blocks: 20.833 ms, so capture times exercise the truncation.
  const auto blocks = read_all(*source, 1000);
  ASSERT_EQ(blocks.size(), 4u);
  std::size_t at = 0;
  for (const auto& b : blocks) {
    EXPECT_EQ(b.first_frame_index, at / 2);
    EXPECT_EQ(b.capture_time_ns, expected_offset_ns(at / 2, 48000));
    ASSERT_EQ(b.samples.size(), 2000u);
    for (float s : b.samples) {
      ASSERT_EQ(s, normalised(written[at])) << c.name << " sample " << at;
      ++at;
    }
  }
  EXPECT_EQ(blocks[0].samples[0], -1.0f);
}

INSTANTIATE_TEST_SUITE_P(
    IntegerFormats, SndfileFormats,
    ::testing::Values(FormatCase{"wav16", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16},
                      FormatCase{"wav24", SF_FORMAT_WAV | SF_FORMAT_PCM_24, 24},
                      FormatCase{"wav32", SF_FORMAT_WAV | SF_FORMAT_PCM_32, 32},
                      FormatCase{"flac16", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 16},
                      FormatCase{"flac24", SF_FORMAT_FLAC | SF_FORMAT_PCM_24, 24}),
    [](const ::testing::TestParamInfo<FormatCase>& p) { return std::string(p.param.name); });

TEST(SndfileAudioSource, FloatWavKeepsItsValues) {
  TempDir dir;
  std::vector<float> written;
  for (int i = 0; i < 960; ++i) written.push_back(std::sin(0.01f * static_cast<float>(i)));
  write_float_file(dir / "f.wav", 48000, 1, written);
  clock::ManualClock clock;
  const auto source = open_path(dir / "f.wav", clock);
  const auto blocks = read_all(*source, 4096);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].samples, written);
}

TEST(SndfileAudioSource, LastBlockIsShort) {
  TempDir dir;
  write_int_file(dir / "a.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1,
                 std::vector<int>(250, 0));
  clock::ManualClock clock;
  const auto blocks = read_all(*open_path(dir / "a.wav", clock), 100);
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_EQ(blocks[2].frames(), 50u);
  EXPECT_EQ(blocks[2].first_frame_index, 200u);
  EXPECT_EQ(blocks[2].capture_time_ns, 12'500'000);  // 200 / 16 kHz
}

TEST(SndfileAudioSource, SidecarGivesTheStartTime) {
  TempDir dir;
  const auto wav = dir / "talk.wav";
  write_int_file(wav, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 48000, 1, std::vector<int>(4800, 0));
  std::ofstream(dir / "talk.wav.time.yaml")
      << "# from the recorder\nstart_time_ns: 1700000000123456789\n";

  clock::ManualClock clock;
  const auto blocks = read_all(*open_path(wav, clock), 480);
  ASSERT_EQ(blocks.size(), 10u);
  for (const auto& b : blocks) {
    EXPECT_EQ(b.capture_time_ns,
              1700000000123456789 + expected_offset_ns(b.first_frame_index, 48000));
  }

  // An explicit start beats the sidecar.
  AudioSourceOptions options;
  options.start_time_ns = 42;
  const auto first = open_path(wav, clock, options)->read(480);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->capture_time_ns, 42);
}

TEST(SndfileAudioSource, WithoutSidecarTimeStartsAtZero) {
  ASSERT_TRUE(have_debian_file(kFrontCenter, "alsa-utils"));
  clock::ManualClock clock(123'000'000'000);  // the clock's origin does not leak into the time base
  const auto first = open_path(kFrontCenter, clock)->read(1);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->capture_time_ns, 0);
}

TEST(SndfileAudioSource, BadSidecarNamesTheFile) {
  TempDir dir;
  const auto wav = dir / "talk.wav";
  write_int_file(wav, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 48000, 1, std::vector<int>(48, 0));
  clock::ManualClock clock;

  std::ofstream(dir / "talk.wav.time.yaml") << "start_time: 5\n";
  EXPECT_TRUE(throws_with<SourceError>([&] { open_path(wav, clock); }, "unknown key 'start_time'"));
  EXPECT_TRUE(throws_with<SourceError>([&] { open_path(wav, clock); }, "talk.wav.time.yaml"));

  std::ofstream(dir / "talk.wav.time.yaml") << "start_time_ns: soon\n";
  EXPECT_TRUE(
      throws_with<SourceError>([&] { open_path(wav, clock); }, "start_time_ns must be an integer"));

  std::ofstream(dir / "talk.wav.time.yaml") << "start_time_ns: [1\n";
  EXPECT_TRUE(throws_with<SourceError>([&] { open_path(wav, clock); }, "sidecar "));
}

TEST(SndfileAudioSource, RealtimePaceAdvancesTheClockByTheAudioDuration) {
  ASSERT_TRUE(have_debian_file(kFrontCenter, "alsa-utils"));
  const auto total = read_wav_facts(kFrontCenter).samples.size();
  const clock::Nanos t0 = 7 * clock::kNanosPerSecond;
  clock::ManualClock clock(t0);
  AudioSourceOptions options;
  options.pace = Pace::kRealtime;
  const auto source = open_path(kFrontCenter, clock, options);
  EXPECT_EQ(clock.now_ns(), t0) << "opening does not wait";
  while (auto b = source->read(480)) {
    // Returned when its last frame is due, measured from the first read.
    ASSERT_EQ(clock.now_ns() - t0, expected_offset_ns(b->first_frame_index + b->frames(), 48000));
  }
  EXPECT_EQ(clock.now_ns() - t0, expected_offset_ns(total, 48000));
}

TEST(SndfileAudioSource, FastPaceDoesNotTouchTheClock) {
  ASSERT_TRUE(have_debian_file(kFrontCenter, "alsa-utils"));
  clock::ManualClock clock(5);
  const auto source = open_path(kFrontCenter, clock, paced(Pace::kFast));
  EXPECT_GT(read_all(*source, 480).size(), 100u);
  EXPECT_EQ(clock.now_ns(), 5);
}

TEST(SndfileAudioSource, RealtimePaceOnTheSteadyClockTakesAtLeastTheDuration) {
  TempDir dir;
  // 40 ms of audio; sleep_until never returns early, so this lower bound cannot flake.
  write_int_file(dir / "short.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 48000, 1,
                 std::vector<int>(1920, 0));
  auto& steady = clock::SteadyClock::instance();
  const auto source = open_path(dir / "short.wav", steady, paced(Pace::kRealtime));
  const auto start = steady.now_ns();
  EXPECT_EQ(read_all(*source, 480).size(), 4u);
  EXPECT_GE(steady.now_ns() - start, 40 * clock::kNanosPerMilli);
}

TEST(SndfileAudioSource, RefusesAnUnexpectedFormat) {
  ASSERT_TRUE(have_debian_file(kFrontCenter, "alsa-utils"));
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_path(kFrontCenter, clock, expecting(44100, std::nullopt)); },
      "is 48000 Hz, expected 44100 Hz"));
  EXPECT_TRUE(
      throws_with<SourceError>([&] { open_path(kFrontCenter, clock, expecting(std::nullopt, 2)); },
                               "has 1 channels, expected 2"));
  EXPECT_NO_THROW(open_path(kFrontCenter, clock, expecting(48000, 1)));
}

TEST(SndfileAudioSource, MissingOrForeignFilesAreClearErrors) {
  TempDir dir;
  clock::ManualClock clock;
  EXPECT_TRUE(
      throws_with<SourceError>([&] { open_path(dir / "none.wav", clock); }, "no such audio file"));
  std::ofstream(dir / "notes.wav") << "these are not samples\n";
  EXPECT_TRUE(throws_with<SourceError>([&] { open_path(dir / "notes.wav", clock); },
                                       "libsndfile cannot read it"));
}

TEST(SndfileAudioSource, ZeroFramesIsAProgrammingError) {
  ASSERT_TRUE(have_debian_file(kFrontCenter, "alsa-utils"));
  clock::ManualClock clock;
  EXPECT_THROW(open_path(kFrontCenter, clock)->read(0), std::invalid_argument);
}

TEST(AudioBackends, SchemesNotBuiltHereSayWhoProvidesThem) {
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_audio_source(parse_input_uri("sim:scene.yaml"), {}, clock); },
      "sim: input is provided by the scene simulator"));
  EXPECT_TRUE(
      throws_with<SourceError>([&] { open_audio_source(parse_input_uri("camera:0"), {}, clock); },
                               "camera:0 is not audio input; audio inputs are alsa:, file:, sim:"));
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_audio_source(parse_input_uri("log:run.siglog"), {}, clock); },
      "is a recorded event log"));
}

// A backend registered later replaces the built-in one for its scheme (here alsa:) and is then
// what open_audio_source() picks, until the built-in is put back.
class ConstantSource final : public AudioSource {
 public:
  AudioFormat format() const override { return {8000, 1}; }
  std::optional<AudioBlock> read(std::size_t frames) override {
    return AudioBlock{0, 0, format(), std::vector<float>(frames, 0.25f)};
  }
  std::string describe() const override { return "constant"; }
};

TEST(AudioBackends, ALaterBackendRegistersWithoutTouchingTheFactory) {
  clock::ManualClock clock;
  ASSERT_TRUE(has_audio_backend(InputUri::Scheme::kAlsa)) << "alsa: is built in";
  std::string seen_target;
  const auto previous = register_audio_backend(
      InputUri::Scheme::kAlsa, [&](const InputUri& uri, const AudioSourceOptions&, clock::Clock&) {
        seen_target = uri.target;
        return std::make_unique<ConstantSource>();
      });
  EXPECT_TRUE(previous) << "the built-in ALSA backend it replaced";
  EXPECT_TRUE(has_audio_backend(InputUri::Scheme::kAlsa));
  const auto source = open_audio_source(parse_input_uri("alsa:hw:1,0"), {}, clock);
  EXPECT_EQ(seen_target, "hw:1,0");
  EXPECT_EQ(source->describe(), "constant");
  EXPECT_EQ(source->read(3)->samples, std::vector<float>(3, 0.25f));

  register_audio_backend(InputUri::Scheme::kAlsa, {});  // remove it
  EXPECT_FALSE(has_audio_backend(InputUri::Scheme::kAlsa));
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_audio_source(parse_input_uri("alsa:default"), {}, clock); },
      "alsa: input is provided by the ALSA backend of sig-sound (not built in this build)"));
  register_audio_backend(InputUri::Scheme::kAlsa, previous);  // restore the built-in
  EXPECT_TRUE(has_audio_backend(InputUri::Scheme::kAlsa));
  EXPECT_TRUE(has_audio_backend(InputUri::Scheme::kFile)) << "built-ins are untouched";
}

}  // namespace
}  // namespace sigtrack::sources

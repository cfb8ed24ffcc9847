// sig-sound on input it cannot use (issue 4, "Bad input"): a WAV of another sample rate, a mono
// WAV, a file that is not audio and a missing ALSA device are refused with a non-zero exit and a
// message that says what was found and what is expected, quickly (never a hang); --help works.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sound_scenes.hpp"

namespace sigtrack::audition::apptest {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

// A 0.5 s 440 Hz tone in every channel.
std::vector<std::vector<float>> tone(int channels, int sample_rate_hz) {
  std::vector<float> x(static_cast<std::size_t>(sample_rate_hz / 2));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 0.1F * static_cast<float>(std::sin(2.0 * std::numbers::pi * 440.0 * i / sample_rate_hz));
  return std::vector<std::vector<float>>(static_cast<std::size_t>(channels), x);
}

struct Outcome {
  std::optional<int> exit_code;
  std::string out, err;
  double wall_s = 0.0;
};

// A deadline far above a refusal's cost (milliseconds) and far below ctest's: a hang fails here.
constexpr auto kDeadline = 20s;

Outcome run(const testing::TempDir& dir, const std::string& tag,
            const std::vector<std::string>& args) {
  const auto start = std::chrono::steady_clock::now();
  testing::ChildProcess p("sig-sound", args, dir.path(), tag);
  Outcome o;
  o.exit_code = p.wait(kDeadline);
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.out = p.out();
  o.err = p.err();
  return o;
}

TEST(SigSoundBadInput, WavOfAnotherSampleRateIsRefusedNamingBothRates) {
  testing::TempDir dir("sound-bad");
  const auto wav = dir / "speech16k.wav";
  write_wav(wav, tone(2, 16000), 16000);
  const auto o =
      run(dir, "rate", {"--input", wav.string(), "--events-out", (dir / "ev.jsonl").string()});
  ASSERT_TRUE(o.exit_code.has_value()) << "no exit within the deadline";
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("16000")) << o.err;  // what was found
  EXPECT_THAT(o.err, HasSubstr("48000")) << o.err;  // what is expected (config/sound.yaml)
  EXPECT_THAT(o.err, HasSubstr("speech16k.wav")) << o.err;
}

TEST(SigSoundBadInput, MonoWavIsRefusedNamingTheChannelCounts) {
  testing::TempDir dir("sound-bad");
  const auto wav = dir / "mono.wav";
  write_wav(wav, tone(1, kFs), kFs);
  const auto o =
      run(dir, "mono", {"--input", wav.string(), "--events-out", (dir / "ev.jsonl").string()});
  ASSERT_TRUE(o.exit_code.has_value()) << "no exit within the deadline";
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("1 channel")) << o.err;  // found
  EXPECT_THAT(o.err, HasSubstr("2")) << o.err;          // expected: two ears
  EXPECT_THAT(o.err, HasSubstr("mono.wav")) << o.err;
}

TEST(SigSoundBadInput, FileThatIsNotAudioIsRefusedNamingIt) {
  testing::TempDir dir("sound-bad");
  const auto bogus = dir.write("notes.wav", "this is not a RIFF file\n");
  const auto o =
      run(dir, "bogus", {"--input", bogus.string(), "--events-out", (dir / "ev.jsonl").string()});
  ASSERT_TRUE(o.exit_code.has_value()) << "no exit within the deadline";
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("notes.wav")) << o.err;
}

TEST(SigSoundBadInput, MissingAlsaDeviceFailsQuicklyWithAClearMessage) {
  testing::TempDir dir("sound-bad");
  const auto o =
      run(dir, "alsa",
          {"--input", "alsa:nonexistent_pcm", "--events-out", (dir / "ev.jsonl").string()});
  ASSERT_TRUE(o.exit_code.has_value()) << "sig-sound hung on a missing ALSA device";
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("nonexistent_pcm")) << o.err;
  // "Quickly": opening a PCM that does not exist fails in milliseconds (the whole run takes
  // about 0.4 s, mostly start-up); 10 s leaves room for a loaded machine while still catching a
  // retry loop or the source's 1 s read timeout repeated.
  EXPECT_LT(o.wall_s, 10.0);
}

TEST(SigSoundBadInput, HelpExitsZeroAndListsInput) {
  testing::TempDir dir("sound-bad");
  const auto o = run(dir, "help", {"--help"});
  ASSERT_TRUE(o.exit_code.has_value());
  EXPECT_EQ(*o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out + o.err, HasSubstr("--input"));
  EXPECT_THAT(o.out + o.err, HasSubstr("--events-out"));
}

}  // namespace
}  // namespace sigtrack::audition::apptest

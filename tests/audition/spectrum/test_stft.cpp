// The STFT: time stamps from block capture times across arbitrary block sizes, scaling and phase
// reference, and exact weighted overlap-add reconstruction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "sigtrack/audition/stft.hpp"
#include "test_signals.hpp"

namespace sigtrack::audition {
namespace {

using sources::frame_offset_ns;

StftConfig small_config() {
  StftConfig c;
  c.frame_size = 1024;
  c.hop_size = 300;  // not a divisor of the frame: the general case
  return c;
}

std::vector<float> ramp_noise(std::size_t frames, int channels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5F, 0.5F);
  std::vector<float> v(frames * static_cast<std::size_t>(channels));
  for (float& x : v) x = u(rng);
  return v;
}

TEST(Stft, FramesAreStampedFromTheBlockOfTheirFirstSample) {
  const StftConfig config = small_config();
  const int rate = config.sample_rate_hz;
  const std::size_t total = 20'000;
  const std::vector<float> samples = ramp_noise(total, 2, 1);
  const clock::Nanos t0 = 1'234'567'890'123;

  // One block: the reference.
  Stft whole(config);
  const std::vector<StftFrame> reference = whole.push(t0, samples);
  // (20000 - 1024) / 300 + 1 = 64 frames complete (the 64th ends at sample 63 * 300 + 1024).
  ASSERT_EQ(reference.size(), 64U);

  // Blocks of awkward sizes: 1, 7, 299, 300, 301, 1023, 1024, 1025, 4097, ... (cycled).
  const std::vector<std::size_t> sizes{1, 7, 299, 300, 301, 1023, 1024, 1025, 4097, 13};
  Stft pieces(config);
  std::vector<StftFrame> got;
  std::size_t pos = 0;
  for (std::size_t i = 0; pos < total; ++i) {
    const std::size_t n = std::min(sizes[i % sizes.size()], total - pos);
    const auto chunk = pieces.push(t0 + frame_offset_ns(pos, rate),
                                   std::span<const float>(samples.data() + 2 * pos, 2 * n));
    got.insert(got.end(), chunk.begin(), chunk.end());
    pos += n;
  }
  ASSERT_EQ(got.size(), reference.size());
  for (std::size_t m = 0; m < got.size(); ++m) {
    const std::uint64_t first = m * 300;
    EXPECT_EQ(got[m].index, m);
    EXPECT_EQ(got[m].first_sample_index, first);
    // The capture time of sample `first` of a stream starting at t0, to the nanosecond: the
    // block's stamp and the offset in the block are each truncated to whole nanoseconds (as a
    // source stamps its blocks), so the sum may be 1 ns short of the whole offset truncated.
    EXPECT_NEAR(got[m].capture_time_ns, t0 + frame_offset_ns(first, rate), 1) << "frame " << m;
    EXPECT_NEAR(got[m].centre_time_ns, t0 + frame_offset_ns(first + 512, rate), 1) << "frame " << m;
    // The one-block stream's frames are exact.
    EXPECT_EQ(reference[m].capture_time_ns, t0 + frame_offset_ns(first, rate)) << "frame " << m;
    // The same samples give the same spectrum, whatever the blocks were (bit-identical: the
    // same FFT on the same input).
    ASSERT_EQ(got[m].values.size(), reference[m].values.size());
    EXPECT_TRUE(std::equal(got[m].values.begin(), got[m].values.end(), reference[m].values.begin()))
        << "frame " << m;
  }
}

TEST(Stft, AJumpInBlockTimeStampsTheFramesThatStartAfterIt) {
  // The source resynchronised: the second block is stamped 5 ms later than the first block's
  // end. Frames starting in the first block keep its time base; frames starting in the second
  // use the second's.
  const StftConfig config = small_config();
  const int rate = config.sample_rate_hz;
  const std::size_t first_block = 3000;
  const std::vector<float> a = ramp_noise(first_block, 2, 2);
  const std::vector<float> b = ramp_noise(3000, 2, 3);
  const clock::Nanos t0 = 10'000'000;
  const clock::Nanos t1 = t0 + frame_offset_ns(first_block, rate) + 5'000'000;
  Stft stft(config);
  std::vector<StftFrame> frames = stft.push(t0, a);
  const auto more = stft.push(t1, b);
  frames.insert(frames.end(), more.begin(), more.end());
  ASSERT_GE(frames.size(), 15U);
  for (const StftFrame& f : frames) {
    const clock::Nanos expected =
        f.first_sample_index < first_block
            ? t0 + frame_offset_ns(f.first_sample_index, rate)
            : t1 + frame_offset_ns(f.first_sample_index - first_block, rate);
    EXPECT_EQ(f.capture_time_ns, expected) << "frame " << f.index;
  }
}

TEST(Stft, ASinusoidOnABinReadsItsAmplitudeAndItsPhaseAtTheFrameCentre) {
  StftConfig config;  // 4096 points at 48 kHz
  Stft stft(config);
  const int k = 64;  // 750 Hz, exactly on a bin
  const double f = k * stft.bin_hz();
  const double amplitude = 0.3;
  const double phase = 1.1;
  test::Stereo s(8192);
  const std::vector<test::Partial> p{{f, amplitude, phase}};
  test::add_partials(s, p, 0.0, config.sample_rate_hz, 0, s.size());
  const auto frames = stft.push(0, s.interleaved());
  ASSERT_FALSE(frames.empty());
  for (const StftFrame& fr : frames) {
    const std::complex<float> x = fr.channel(0)[k];
    // |X| = A by the 2 / sum w scaling (float FFT: 1e-4 relative).
    EXPECT_NEAR(std::abs(x), amplitude, 1e-4);
    // arg X = the partial's phase at the centre sample, 2 pi f (first + N/2) / rate + phase.
    const double centre_s =
        static_cast<double>(fr.first_sample_index + 2048) / config.sample_rate_hz;
    const double expected = 2.0 * std::numbers::pi * f * centre_s + phase;
    EXPECT_NEAR(test::wrapped(std::arg(x), expected), 0.0, 1e-3) << "frame " << fr.index;
  }
}

TEST(Stft, WeightedOverlapAddOfTheFramesGivesTheSignalBack) {
  const StftConfig config = small_config();
  Stft stft(config);
  const std::size_t total = 6000;
  const std::vector<float> x = ramp_noise(total, 2, 4);
  const auto frames = stft.push(0, x);
  std::vector<double> sum(total, 0.0);
  std::vector<float> out(static_cast<std::size_t>(config.frame_size));
  for (const StftFrame& f : frames) {
    stft.inverse_frame(f.channel(1), out);
    for (std::size_t i = 0; i < out.size(); ++i) sum[f.first_sample_index + i] += out[i];
  }
  // Samples covered by complete frame sets (past the first frame's rising half, before the last
  // frame's end), compared with the right channel: float FFT round trip, 1e-5.
  const std::size_t end = frames.back().first_sample_index + 300;
  for (std::size_t s = 600; s < end; ++s) {
    const double y = sum[s] / stft.synthesis_norm(s);
    ASSERT_NEAR(y, x[2 * s + 1], 1e-5) << "sample " << s;
  }
}

TEST(Stft, RefusesBlocksOfAnotherFormatOrOfPartialSampleFrames) {
  Stft stft(StftConfig{});
  sources::AudioBlock block;
  block.format = {44100, 2};
  block.samples.assign(200, 0.0F);
  try {
    stft.push(block);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("44100 Hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 48000 Hz"), std::string::npos) << e.what();
  }
  const std::vector<float> odd(3, 0.0F);
  EXPECT_THROW(stft.push(0, odd), std::invalid_argument);
  StftConfig bad;
  bad.hop_size = bad.frame_size + 1;
  EXPECT_THROW(Stft{bad}, std::invalid_argument);
}

TEST(Stft, FourChannelsAreTransformedEach) {
  StftConfig config = small_config();
  config.channels = 4;
  Stft stft(config);
  // Channel c holds a bin-centred sinusoid at bin 10 (c + 1): each shows up in its own channel.
  const std::size_t total = 2048;
  std::vector<float> x(total * 4);
  for (std::size_t i = 0; i < total; ++i) {
    for (int c = 0; c < 4; ++c) {
      const double f = 10.0 * (c + 1) * stft.bin_hz();
      x[4 * i + static_cast<std::size_t>(c)] =
          static_cast<float>(std::cos(2.0 * std::numbers::pi * f * i / config.sample_rate_hz));
    }
  }
  const auto frames = stft.push(0, x);
  ASSERT_FALSE(frames.empty());
  for (int c = 0; c < 4; ++c) {
    const auto ch = frames.front().channel(c);
    EXPECT_NEAR(std::abs(ch[static_cast<std::size_t>(10 * (c + 1))]), 1.0, 1e-4) << c;
    // Another channel's bin holds (almost) nothing: Hann leakage 10 bins away is < -60 dB.
    const int other = 10 * ((c + 1) % 4 + 1);
    EXPECT_LT(std::abs(ch[static_cast<std::size_t>(other)]), 1e-3) << c;
  }
}

}  // namespace
}  // namespace sigtrack::audition

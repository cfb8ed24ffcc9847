// Resampling to the feature rate (libsoxr): a tone keeps its frequency and level, what lies
// above the new Nyquist frequency is removed, and streaming in blocks gives the one-shot result.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sigtrack/speaker/resampler.hpp"

namespace sigtrack::speaker {
namespace {

std::vector<float> tone(double hz, int rate, double seconds, double amplitude) {
  std::vector<float> x(static_cast<std::size_t>(seconds * rate));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(
        amplitude * std::sin(2.0 * std::numbers::pi * hz * static_cast<double>(i) / rate));
  return x;
}

double rms(const std::vector<float>& x, std::size_t from, std::size_t to) {
  double s = 0.0;
  for (std::size_t i = from; i < to; ++i) s += static_cast<double>(x[i]) * x[i];
  return std::sqrt(s / static_cast<double>(to - from));
}

TEST(Resampler, ToneKeepsFrequencyLevelAndLength) {
  const auto x = tone(1000.0, 48000, 1.0, 0.5);
  const auto y = resample(x, 48000, 8000);
  // 48000 samples at 48 kHz are 8000 at 8 kHz (soxr may round the last one).
  EXPECT_NEAR(static_cast<double>(y.size()), 8000.0, 2.0);
  // Level: 0.5 / sqrt 2 away from the edges (the filter's transients).
  EXPECT_NEAR(rms(y, 400, 7600), 0.5 / std::sqrt(2.0), 0.005);
  // Frequency and phase: the output is the same sine sampled at 8 kHz (soxr keeps the phase).
  double worst = 0.0;
  for (std::size_t i = 400; i < 7600; ++i)
    worst = std::max(worst, std::abs(y[i] - 0.5 * std::sin(2.0 * std::numbers::pi * 1000.0 *
                                                           static_cast<double>(i) / 8000.0)));
  EXPECT_LT(worst, 0.01);  // 2 % of the amplitude: soxr HQ is far better than this
}

TEST(Resampler, RemovesWhatLiesAboveTheNewNyquist) {
  const auto x = tone(6000.0, 48000, 1.0, 0.5);  // above 4 kHz
  const auto y = resample(x, 48000, 8000);
  EXPECT_LT(rms(y, 400, 7600), 0.5 / std::sqrt(2.0) * 1e-3);  // at least 60 dB down
}

TEST(Resampler, StreamingInBlocksEqualsOneShot) {
  const auto x = tone(440.0, 44100, 0.7, 0.3);
  const auto once = resample(x, 44100, 8000);
  Resampler r(44100, 8000);
  std::vector<float> streamed;
  for (std::size_t i = 0; i < x.size(); i += 441)
    r.process(std::span<const float>(x).subspan(i, std::min<std::size_t>(441, x.size() - i)),
              streamed);
  r.flush(streamed);
  ASSERT_EQ(streamed.size(), once.size());
  for (std::size_t i = 0; i < once.size(); ++i) ASSERT_NEAR(streamed[i], once[i], 1e-5) << i;
}

TEST(Resampler, SameRateIsACopy) {
  const auto x = tone(440.0, 8000, 0.1, 0.3);
  Resampler r(8000, 8000);
  EXPECT_TRUE(r.passthrough());
  std::vector<float> y;
  r.process(x, y);
  r.flush(y);
  EXPECT_EQ(y, x);
  EXPECT_THROW(Resampler(0, 8000), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::speaker

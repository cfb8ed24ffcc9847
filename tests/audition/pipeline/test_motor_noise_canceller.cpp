#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sigtrack/audition/motor_noise_canceller.hpp"

namespace sigtrack::audition {
namespace {

constexpr int kFs = 48000;

double rms(const std::vector<float>& x, std::size_t from, std::size_t to, std::size_t stride,
           std::size_t offset) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = from; i < to; ++i, ++n) {
    const double v = x[i * stride + offset];
    sum += v * v;
  }
  return std::sqrt(sum / static_cast<double>(n));
}

// A motor noise reaching the inner mics directly and the ears through short, different
// filters (the cover and the head), plus a talker that only the ears hear well.
struct Scene {
  std::vector<float> interleaved;    // 4 channels
  std::vector<float> noise_in_ears;  // 2 channels: what a perfect canceller would remove
};

Scene make_scene(std::size_t frames, bool with_talker) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> motor(frames), motor2(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    // Whine (harmonics of 400 Hz) plus broadband: like sim/audio's motor model.
    const double t = static_cast<double>(i) / kFs;
    motor[i] = 0.02 * (std::sin(2 * M_PI * 400 * t) + 0.5 * std::sin(2 * M_PI * 800 * t)) +
               0.01 * gauss(rng);
    motor2[i] = 0.01 * gauss(rng);  // a second, independent noise source (the other gear)
  }
  // Paths to the ears: a few taps each, known.
  const std::vector<double> to_left{0.0, 0.3, -0.1, 0.05};
  const std::vector<double> to_right{0.2, 0.0, 0.1, 0.0, -0.05};
  const std::vector<double> second_to_left{0.1, 0.05};
  const std::vector<double> second_to_right{0.0, 0.0, 0.15};
  Scene s;
  s.interleaved.assign(frames * 4, 0.0F);
  s.noise_in_ears.assign(frames * 2, 0.0F);
  auto fir = [&](const std::vector<double>& src, const std::vector<double>& h, std::size_t i) {
    double y = 0.0;
    for (std::size_t k = 0; k < h.size() && k <= i; ++k) y += h[k] * src[i - k];
    return y;
  };
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / kFs;
    const double talker = with_talker ? 0.01 * std::sin(2 * M_PI * 220 * t) : 0.0;
    const double nl = fir(motor, to_left, i) + fir(motor2, second_to_left, i);
    const double nr = fir(motor, to_right, i) + fir(motor2, second_to_right, i);
    s.noise_in_ears[2 * i] = static_cast<float>(nl);
    s.noise_in_ears[2 * i + 1] = static_cast<float>(nr);
    s.interleaved[4 * i] = static_cast<float>(talker + nl);
    s.interleaved[4 * i + 1] = static_cast<float>(talker + nr);
    s.interleaved[4 * i + 2] = static_cast<float>(motor[i]);
    s.interleaved[4 * i + 3] = static_cast<float>(motor2[i]);
  }
  return s;
}

TEST(MotorNoiseCanceller, RemovesMotorNoiseThatReachesTheEarsThroughShortPaths) {
  const std::size_t frames = kFs;  // 1 s of a turning body
  const Scene s = make_scene(frames, false);
  MotorNoiseCanceller c(MotorNoiseCancellerConfig{});
  std::vector<float> out(frames * 2);
  c.process(s.interleaved.data(), frames, true, out.data());
  // After 0.5 s of adaptation the residual must be far below the noise: the paths are shorter
  // than the filter, so the optimum is exact; 20 dB is a loose bound for NLMS misadjustment.
  for (std::size_t ear = 0; ear < 2; ++ear) {
    const double before = rms(s.noise_in_ears, frames / 2, frames, 2, ear);
    const double after = rms(out, frames / 2, frames, 2, ear);
    EXPECT_LT(after, before * 0.1) << "ear " << ear;
  }
}

TEST(MotorNoiseCanceller, KeepsTheTalkerTheInnerMicsDoNotHear) {
  const std::size_t frames = kFs;
  const Scene s = make_scene(frames, true);
  MotorNoiseCanceller c(MotorNoiseCancellerConfig{});
  std::vector<float> out(frames * 2);
  c.process(s.interleaved.data(), frames, true, out.data());
  // The talker is 0.01 / sqrt(2) RMS; after cancellation the output is the talker plus a small
  // residual, so its RMS must stay within 10 % of the talker's (noise is >= 20 dB down).
  const double talker_rms = 0.01 / std::sqrt(2.0);
  for (std::size_t ear = 0; ear < 2; ++ear) {
    EXPECT_NEAR(rms(out, frames / 2, frames, 2, ear), talker_rms, 0.1 * talker_rms) << ear;
  }
}

TEST(MotorNoiseCanceller, DoesNotAdaptWhileTheMotorIsStill) {
  const std::size_t frames = kFs / 2;
  const Scene s = make_scene(frames, true);
  MotorNoiseCanceller c(MotorNoiseCancellerConfig{});
  std::vector<float> out(frames * 2);
  c.process(s.interleaved.data(), frames, false, out.data());
  // Untrained weights are zero: the ears pass through unchanged.
  for (std::size_t i = 0; i < frames; ++i) {
    ASSERT_EQ(out[2 * i], s.interleaved[4 * i]);
    ASSERT_EQ(out[2 * i + 1], s.interleaved[4 * i + 1]);
  }
}

TEST(MotorNoiseCanceller, RefusesABadStep) {
  MotorNoiseCancellerConfig bad;
  bad.step = 2.5;
  EXPECT_THROW(MotorNoiseCanceller{bad}, std::invalid_argument);
  bad.step = 0.1;
  bad.taps = 0;
  EXPECT_THROW(MotorNoiseCanceller{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::audition

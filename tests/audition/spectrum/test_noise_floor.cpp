// The adaptive noise floor: converges to a known white-noise level, follows the room getting
// quieter and louder, and comes down after a loud start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sigtrack/audition/peaks.hpp"
#include "sigtrack/audition/stft.hpp"
#include "test_signals.hpp"

namespace sigtrack::audition {
namespace {

constexpr int kRate = 48000;
constexpr int kFrame = 4096;

// Runs the detector over `s` and records, per frame, the mean and median over the band's bins
// of floor / expected(t), in dB.
struct FloorTrace {
  std::vector<double> time_s;
  std::vector<double> mean_db;        // 10 log10(mean over bins of floor / expected)
  std::vector<double> median_abs_db;  // median over bins of |10 log10(floor / expected)|
};

template <class Expected>
FloorTrace trace_floor(const test::Stereo& s, Expected expected_at) {
  SpectrumConfig config;
  Stft stft(config.stft);
  PeakDetector detector(config);
  FloorTrace trace;
  const int lo = static_cast<int>(std::ceil(90.0 / stft.bin_hz()));
  const int hi = static_cast<int>(std::floor(3000.0 / stft.bin_hz()));
  stft.push(0, s.interleaved(), [&](const StftFrame& f) {
    detector.process(f);  // the floor has now learned frame f
    const double t = static_cast<double>(f.first_sample_index + kFrame) / kRate;
    const double expected = expected_at(t);
    double sum = 0.0;
    std::vector<double> abs_db;
    for (int k = lo; k <= hi; ++k) {
      const double r = detector.floor_power(k) / expected;
      sum += r;
      abs_db.push_back(std::abs(10.0 * std::log10(r)));
    }
    std::nth_element(abs_db.begin(),
                     abs_db.begin() + static_cast<std::ptrdiff_t>(abs_db.size() / 2), abs_db.end());
    trace.time_s.push_back(t);
    trace.mean_db.push_back(10.0 * std::log10(sum / (hi - lo + 1)));
    trace.median_abs_db.push_back(abs_db[abs_db.size() / 2]);
  });
  return trace;
}

TEST(NoiseFloor, ConvergesToTheLevelOfWhiteNoise) {
  // sigma = 0.01 in each ear, independent: the ears' mean power per bin has mean 6 sigma^2 / N
  // (test_signals.hpp). The tracker's recursive mean is unbiased but for the truncation at 5x
  // (< 0.3 % for Gamma(2) power); one bin's estimate spreads by 16 % (EMA of beta = 0.095 over
  // power of CV 0.71), the mean over ~250 bins by ~1.5 % (adjacent Hann bins correlate).
  // Bounds: the mean within +-0.4 dB, the median bin within 1 dB, from 1 s on. The 0.4 dB is
  // the cap's: a floor held within 6 dB of the 1.5 s minimum of S (lightly smoothed, ~Gamma(4)
  // on noise) is clipped in the bins whose minimum dips more than 6 dB below their mean, a few
  // in a hundred (measured -0.35 dB at worst; with the cap at 20 dB, within 0.25 dB).
  const double sigma = 0.01;
  test::Stereo s(4 * kRate);
  test::add_white_noise(s, sigma, 21);
  const double expected = test::hann_white_noise_power(sigma, kFrame);
  const FloorTrace trace = trace_floor(s, [&](double) { return expected; });
  int checked = 0;
  for (std::size_t i = 0; i < trace.time_s.size(); ++i) {
    if (trace.time_s[i] < 1.0) continue;
    ++checked;
    EXPECT_NEAR(trace.mean_db[i], 0.0, 0.4) << "t = " << trace.time_s[i];
    EXPECT_LT(trace.median_abs_db[i], 1.0) << "t = " << trace.time_s[i];
  }
  EXPECT_GT(checked, 80);
}

TEST(NoiseFloor, FollowsTheRoomGettingQuieterAndLouder) {
  // 3 s at sigma 0.01, 3 s at 0.001 (-20 dB), 6 s at 0.01 again (+20 dB).
  // Quieter: every frame is below the floor, so the recursive mean falls with its 300 ms time
  // constant (the 20 dB excess is < 0.5 dB after 2 s: 100 e^{-2/0.3} = 0.13): within 1 dB
  // from 2 s after the step.
  // Louder: the frames are 100x the floor, above 5x, so it rises at 5 dB/s until within 7 dB
  // (2.6 s), then the mean takes over: within 1 dB from 4.5 s after the step.
  const std::size_t step1 = 3 * kRate;
  const std::size_t step2 = 6 * kRate;
  test::Stereo s(12 * kRate);
  test::add_white_noise(s, 0.01, 22, 0, step1);
  test::add_white_noise(s, 0.001, 23, step1, step2);
  test::add_white_noise(s, 0.01, 24, step2, s.size());
  const double loud = test::hann_white_noise_power(0.01, kFrame);
  const double quiet = test::hann_white_noise_power(0.001, kFrame);
  // The frames that straddle a step are excluded from the checks below.
  const auto expected = [&](double t) { return t < 3.0 ? loud : (t < 6.0 ? quiet : loud); };
  const FloorTrace trace = trace_floor(s, expected);
  int quiet_checked = 0;
  int loud_checked = 0;
  for (std::size_t i = 0; i < trace.time_s.size(); ++i) {
    const double t = trace.time_s[i];
    if (t >= 5.0 && t < 6.0) {
      ++quiet_checked;
      EXPECT_NEAR(trace.mean_db[i], 0.0, 1.0) << "quiet, t = " << t;
    }
    if (t >= 10.5) {
      ++loud_checked;
      EXPECT_NEAR(trace.mean_db[i], 0.0, 1.0) << "loud again, t = " << t;
    }
    // While the floor rises it never overshoots the new level (it approaches from below).
    if (t >= 6.1) {
      EXPECT_LT(trace.mean_db[i], 1.0) << "t = " << t;
    }
  }
  EXPECT_GT(quiet_checked, 25);
  EXPECT_GT(loud_checked, 40);
}

TEST(NoiseFloor, ALoudStartIsForgottenWithinTwoAndAHalfSeconds) {
  // The first 0.2 s are 30 dB louder (a talker at the stream's start): the floor starts there.
  // On the quiet noise after it, the lightly smoothed minimum falls 30 dB in ~0.5 s and caps the
  // floor at it + 6 dB; the recursive mean removes the rest (6 dB in 0.4 s): within 3 dB of
  // the quiet level by 2.5 s.
  const std::size_t loud_end = kRate / 5;
  test::Stereo s(4 * kRate);
  test::add_white_noise(s, 0.0316, 25, 0, loud_end);
  test::add_white_noise(s, 0.001, 26, loud_end, s.size());
  const double quiet = test::hann_white_noise_power(0.001, kFrame);
  const FloorTrace trace = trace_floor(s, [&](double) { return quiet; });
  int checked = 0;
  for (std::size_t i = 0; i < trace.time_s.size(); ++i) {
    if (trace.time_s[i] < 2.5) continue;
    ++checked;
    EXPECT_NEAR(trace.mean_db[i], 0.0, 3.0) << "t = " << trace.time_s[i];
  }
  EXPECT_GT(checked, 30);
}

// Two voices talking at once without a pause, their F0s gliding (vibrato and intonation): 12
// harmonics each, 30 dB over the room noise, sweeping through the bins between them.
test::Stereo two_voices_without_pause(double seconds, double sigma) {
  test::Stereo s(static_cast<std::size_t>(seconds * kRate));
  const double amplitude = 31.6 * sigma / 12.0;  // the complex's rms ~30 dB over one ear's noise
  struct Voice {
    double f0_hz, glide, rate_hz, tau_s;
  };
  for (const Voice v : {Voice{125.0, 0.12, 0.9, 3e-4}, Voice{215.0, 0.10, 0.6, -2e-4}}) {
    std::vector<double> phase(13, 0.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double t = static_cast<double>(i) / kRate;
      const double f0 =
          v.f0_hz * (1.0 + v.glide * std::sin(2.0 * std::numbers::pi * v.rate_hz * t));
      for (int n = 1; n <= 12; ++n) {
        phase[static_cast<std::size_t>(n)] += 2.0 * std::numbers::pi * n * f0 / kRate;
        const double ph = phase[static_cast<std::size_t>(n)] + 0.7 * n * n;
        s.left[i] += amplitude * std::cos(ph);
        s.right[i] += amplitude * std::cos(ph - 2.0 * std::numbers::pi * n * f0 * v.tau_s);
      }
    }
  }
  test::add_white_noise(s, sigma, 27);
  return s;
}

TEST(NoiseFloor, StaysNearTheRoomWhileTwoVoicesTalkWithoutAPause) {
  // Between a gliding voice's partials the bins hold its sidelobes and sweeps most of the time,
  // within 7 dB of the floor, so the recursive mean of "noise-like" frames creeps up towards the
  // speech (Hirsch's method overestimates in long speech); the minimum over 1.5 s still sees the
  // room in the gaps, and the cap holds the floor within cap_above_min_db (6 dB) of it. Checked:
  // after 2 s of talk (the creep has had time), the median bin's floor stays within 7 dB of the
  // room's noise: the cap, plus 1 dB for a minimum that the sweeps lift over the noise's own
  // minimum (measured 5.6 dB at worst). A floor held only at the minimum + 20 dB sits 11-12 dB
  // over the room here, and a weaker voice's partials 8 dB over the room go unseen.
  const double sigma = 0.001;
  const test::Stereo s = two_voices_without_pause(6.0, sigma);
  const double noise = test::hann_white_noise_power(sigma, kFrame);
  SpectrumConfig config;
  Stft stft(config.stft);
  PeakDetector detector(config);
  const int lo = static_cast<int>(std::ceil(90.0 / stft.bin_hz()));
  const int hi = static_cast<int>(std::floor(3000.0 / stft.bin_hz()));
  int checked = 0;
  double worst_db = -100.0;
  stft.push(0, s.interleaved(), [&](const StftFrame& f) {
    detector.process(f);
    const double t = static_cast<double>(f.first_sample_index + kFrame) / kRate;
    if (t < 2.0) return;
    std::vector<double> db;
    for (int k = lo; k <= hi; ++k) db.push_back(10.0 * std::log10(detector.floor_power(k) / noise));
    std::nth_element(db.begin(), db.begin() + static_cast<std::ptrdiff_t>(db.size() / 2), db.end());
    worst_db = std::max(worst_db, db[db.size() / 2]);
    ++checked;
  });
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst_db, 7.0);
}

TEST(NoiseFloor, NeverFallsBelowItsMinimumPower) {
  NoiseFloorConfig config;
  NoiseFloor floor(config, 4, 0.03);
  const std::vector<float> zeros(4, 0.0F);
  for (int i = 0; i < 50; ++i) floor.update(zeros);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(floor.floor(k), config.min_power);
  EXPECT_THROW(floor.update(std::vector<float>(3, 0.0F)), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::audition

// Spectral peaks of a harmonic complex with an interaural delay: frequencies, power, the
// interaural phase at each peak, the band limits.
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

struct PeakRun {
  std::vector<PeakFrame> frames;
};

PeakRun detect(const test::Stereo& s, const SpectrumConfig& config = {}) {
  Stft stft(config.stft);
  PeakDetector detector(config);
  PeakRun run;
  stft.push(0, s.interleaved(),
            [&](const StftFrame& f) { run.frames.push_back(detector.process(f)); });
  return run;
}

// Frames whose whole window lies in [begin, end) samples.
bool inside(const PeakFrame& f, std::size_t begin, std::size_t end, int frame_size = 4096) {
  return f.first_sample_index >= begin && f.first_sample_index + frame_size <= end;
}

TEST(Peaks, AHarmonicComplexGivesOnePeakPerHarmonicWithItsInterauralPhase) {
  // F0 150 Hz, harmonics 1..10 (150..1500 Hz) of amplitude 0.05, after 0.5 s of noise alone
  // (the floor must learn the room first: a tone present from the first frame IS the room).
  // Right ear 0.25 ms late (a source on the left): IPD = +2 pi f tau (evidence.hpp).
  const double f0 = 150.0;
  const double tau = 0.25e-3;
  const double amplitude = 0.05;
  const std::size_t onset = kRate / 2;
  test::Stereo s(3 * kRate / 2);
  // Noise for a per-bin SNR of the harmonics of about 40 dB: a harmonic's peak power is
  // A^2 = 2.5e-3; the noise's 6 sigma^2 / N = 2.5e-7 for sigma = 0.013.
  const double sigma = 0.013;
  test::add_white_noise(s, sigma, 7);
  test::add_partials(s, test::harmonic_partials(f0, 10, amplitude), tau, kRate, onset, s.size());

  const PeakRun run = detect(s);
  int checked = 0;
  int extra = 0;
  for (const PeakFrame& f : run.frames) {
    if (!inside(f, onset, s.size())) continue;
    ++checked;
    int matched = 0;
    for (int n = 1; n <= 10; ++n) {
      const double fn = n * f0;
      const SpectralPeak* nearest = nullptr;
      for (const SpectralPeak& p : f.peaks) {
        if (nearest == nullptr ||
            std::abs(p.frequency_hz - fn) < std::abs(nearest->frequency_hz - fn)) {
          nearest = &p;
        }
      }
      ASSERT_NE(nearest, nullptr);
      const SpectralPeak& p = *nearest;
      ++matched;
      // Sub-bin frequency: the log-parabola's bias on a Hann window is < 0.016 bin (closed form,
      // see peaks.hpp), leakage from the neighbours 12.8 bins away (< -70 dB) and the 40 dB SNR
      // add < 0.01 bin: 0.03 bin = 0.35 Hz.
      EXPECT_NEAR(p.frequency_hz, fn, 0.03 * 48000.0 / 4096.0) << "harmonic " << n;
      // Power A^2 in this STFT's scaling: the parabola's peak is within 0.33 dB; noise at -40 dB
      // moves it by < 0.1 dB: 0.5 dB.
      EXPECT_NEAR(10.0 * std::log10(p.power / (amplitude * amplitude)), 0.0, 0.5) << n;
      // SNR over the floor, the noise's 6 sigma^2 / N: the floor rises 5 dB/s under a steady
      // partial (< 1 s of it here: < 5 dB); its own per-bin spread is 0.7 dB for independent
      // frames, about 0.9 dB with the frames' 65 % overlap (3 sigma: 2.7 dB); the power's 0.5 dB.
      const double expected_snr =
          10.0 * std::log10(amplitude * amplitude / test::hann_white_noise_power(sigma, 4096));
      EXPECT_GT(p.snr_db, expected_snr - 8.2) << n;
      EXPECT_LT(p.snr_db, expected_snr + 3.2) << n;
      // IPD: arg(X_L conj X_R) = 2 pi f tau. The noise at -40 dB gives each ear's phase a
      // 0.007 rad spread, the difference 0.01 rad: 0.05 rad is 5 sigma.
      const double ipd = std::arg(p.left * std::conj(p.right));
      EXPECT_NEAR(test::wrapped(ipd, 2.0 * std::numbers::pi * fn * tau), 0.0, 0.05) << n;
      // Equal levels at both ears: IID 0 dB; the noise's spread of the difference is 0.09 dB.
      EXPECT_NEAR(10.0 * std::log10(std::norm(p.left) / std::norm(p.right)), 0.0, 0.5) << n;
    }
    extra += static_cast<int>(f.peaks.size()) - matched;
  }
  EXPECT_GE(checked, 10);
  // Noise peaks: a noise bin (Gamma(2) power, independent ears) exceeds 6.3x a floor at its mean
  // in ~5e-5 of frames. But the floor is held within 6 dB of the bin's 1.5 s minimum
  // (noise_floor.hpp), so where that minimum dipped the floor is clipped up to ~3 dB low, and
  // such a bin exceeds it in ~1e-2 of frames: with one bin in ten clipped, 200 noise bins give
  // ~0.3 per frame (measured 0.39; with the minimum + 20 dB, < 0.2): bound 0.6.
  EXPECT_LE(extra, 3 * checked / 5) << "noise peaks in " << checked << " frames";
}

// nearest_peaks: peaks at bins 10, 12 and 20, lobes of +-2 bins, bins 8..23. Bin 11 is as near
// 10 as 12 (the first wins), 13 and 14 are 12's, 15-17 no peak's, 18-22 20's, 23 beyond it.
TEST(Peaks, EachBinBelongsToTheNearestPeakWithinItsLobe) {
  std::vector<SpectralPeak> peaks(3);
  peaks[0].bin = 10;
  peaks[1].bin = 12;
  peaks[2].bin = 20;
  std::vector<int> nearest(16, 7), distance;
  nearest_peaks(peaks, 8, 2, nearest, distance);
  const std::vector<int> expected = {0, 0, 0, 0, 1, 1, 1, -1, -1, -1, 2, 2, 2, 2, 2, -1};
  EXPECT_EQ(nearest, expected);
}

TEST(Peaks, OnlyThe90HzTo3kHzBandPasses) {
  // Partials at 50, 100, 2900 and 3100 Hz (50 and 100 are 4.3 bins apart: two main lobes):
  // 100 and 2900 are peaks, 50 and 3100 are not. Checked from 1 s after their onset, when the
  // floor has learned where their far skirts lie.
  test::Stereo s(2 * kRate);
  test::add_white_noise(s, 0.01, 8);
  const std::vector<test::Partial> partials{
      {50.0, 0.05, 0.0}, {100.0, 0.05, 0.0}, {2900.0, 0.05, 0.0}, {3100.0, 0.05, 0.0}};
  test::add_partials(s, partials, 0.0, kRate, kRate / 4, s.size());
  const PeakRun run = detect(s);
  int checked = 0;
  for (const PeakFrame& f : run.frames) {
    if (!inside(f, kRate / 4 + kRate, s.size())) continue;
    ++checked;
    // (Noise alone makes a peak now and then, see above: only the partials' places are checked.)
    const auto near = [&f](double hz) {
      return std::count_if(f.peaks.begin(), f.peaks.end(), [hz](const SpectralPeak& p) {
        return std::abs(p.frequency_hz - hz) < 30.0;
      });
    };
    EXPECT_EQ(near(50.0), 0) << "frame " << f.frame_index;
    EXPECT_EQ(near(3100.0), 0) << "frame " << f.frame_index;
    ASSERT_EQ(near(100.0), 1) << "frame " << f.frame_index;
    ASSERT_EQ(near(2900.0), 1) << "frame " << f.frame_index;
    for (const SpectralPeak& p : f.peaks) {
      EXPECT_GE(p.frequency_hz, 90.0);
      EXPECT_LE(p.frequency_hz, 3000.0);
      if (std::abs(p.frequency_hz - 100.0) < 30.0) {
        EXPECT_NEAR(p.frequency_hz, 100.0, 0.5);
      }
      if (std::abs(p.frequency_hz - 2900.0) < 30.0) {
        EXPECT_NEAR(p.frequency_hz, 2900.0, 0.5);
      }
    }
  }
  EXPECT_GE(checked, 5);
}

TEST(Peaks, NothingIsAPeakBeforeTheFloorHasSeenAFrame) {
  test::Stereo s(8192);
  test::add_partials(s, test::harmonic_partials(200.0, 5, 0.1), 0.0, kRate, 0, s.size());
  const PeakRun run = detect(s);
  ASSERT_FALSE(run.frames.empty());
  EXPECT_TRUE(run.frames.front().peaks.empty());
}

TEST(Peaks, MaxPeaksKeepsTheStrongest) {
  SpectrumConfig config;
  config.peaks.max_peaks = 3;
  test::Stereo s(kRate);
  test::add_white_noise(s, 0.001, 9);
  // Five partials of rising amplitude: the three loudest (the last three) remain.
  std::vector<test::Partial> partials;
  for (int i = 0; i < 5; ++i) partials.push_back({300.0 + 200.0 * i, 0.01 * (i + 1), 0.0});
  test::add_partials(s, partials, 0.0, kRate, kRate / 4, s.size());
  const PeakRun run = detect(s, config);
  const PeakFrame& last = run.frames.back();
  ASSERT_EQ(last.peaks.size(), 3U);
  EXPECT_NEAR(last.peaks[0].frequency_hz, 700.0, 0.5);
  EXPECT_NEAR(last.peaks[1].frequency_hz, 900.0, 0.5);
  EXPECT_NEAR(last.peaks[2].frequency_hz, 1100.0, 0.5);
}

TEST(Peaks, ARiseIsMeasuredAgainstTheSameBinBeforeTheOnset) {
  // A partial 30 dB over the per-bin noise appears abruptly at `onset`. The frame starting in
  // [onset - 1440, onset) holds it over >= 65 % of its window (>= 78 % of the Hann weight:
  // -2.2 dB) and its lookback frame (3 frames = 90 ms earlier) ends before the onset: it rises by
  // about 28 dB (minus the noise sample's own spread there: > 15 dB). A steady partial rises 0
  // (within the 30 dB SNR's +-0.3 dB and the floor's spread: < 3 dB).
  const double sigma = 0.01;
  const double amplitude = std::sqrt(1000.0 * test::hann_white_noise_power(sigma, 4096));
  test::Stereo s(kRate * 3 / 2);
  test::add_white_noise(s, sigma, 10);
  const std::size_t onset = kRate / 2;
  test::add_partials(s, {{1000.0, amplitude, 0.0}}, 0.0, kRate, onset, s.size());
  const PeakRun run = detect(s);
  double onset_rise = -1e9;
  int steady = 0;
  for (const PeakFrame& f : run.frames) {
    for (const SpectralPeak& p : f.peaks) {
      if (std::abs(p.frequency_hz - 1000.0) > 2.0) continue;
      if (f.first_sample_index >= onset + 4 * 1440) {
        EXPECT_LT(std::abs(p.rise_db), 3.0) << "frame " << f.frame_index;
        ++steady;
      } else if (f.first_sample_index < onset) {
        onset_rise = std::max(onset_rise, p.rise_db);
      }
    }
  }
  EXPECT_GT(onset_rise, 15.0);
  EXPECT_GE(steady, 10);
}

}  // namespace
}  // namespace sigtrack::audition

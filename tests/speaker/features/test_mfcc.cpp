// MFCC features (speaker/features): the mel scale, the filterbank, the cepstra against a direct
// evaluation of their definition (a naive DFT and the DCT-II as a cosine sum, in double), deltas
// and normalisation against hand-computed values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "sigtrack/speaker/mfcc.hpp"

namespace sigtrack::speaker {
namespace {

std::vector<float> noise(std::size_t n, unsigned seed, float rms = 0.1F) {
  std::mt19937 g(seed);
  std::normal_distribution<float> d(0.0F, rms);
  std::vector<float> x(n);
  for (auto& v : x) v = d(g);
  return x;
}

TEST(MelScale, MatchesTheFormulaAndInverts) {
  // 2595 log10(1 + 700/700) = 2595 log10 2 = 781.17...
  EXPECT_NEAR(hz_to_mel(700.0), 2595.0 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(hz_to_mel(1000.0), 1000.0, 0.1);  // the scale's anchor: 1 kHz ~ 1000 mel
  for (double hz : {0.0, 100.0, 440.0, 3800.0}) EXPECT_NEAR(mel_to_hz(hz_to_mel(hz)), hz, 1e-6);
}

TEST(Mfcc, FrameSizesFollowTheConfig) {
  const MfccExtractor m{MfccConfig{}};
  EXPECT_EQ(m.frame_samples(), 200);  // 25 ms at 8 kHz
  EXPECT_EQ(m.hop_samples(), 80);     // 10 ms
  EXPECT_EQ(m.fft_size(), 256);
  EXPECT_EQ(m.dims(), 38);              // c1..c19 and their deltas
  EXPECT_EQ(m.frame_count(8000), 98U);  // 1 + (8000 - 200) / 80
  EXPECT_EQ(m.frame_count(199), 0U);
}

// HTK-style triangles: each peaks at 1 on its centre, and neighbours cross so that the weights
// sum to 1 everywhere between the first and the last centre.
TEST(Mfcc, FilterbankTrianglesPartitionTheBand) {
  const MfccConfig c;
  const MfccExtractor m(c);
  const auto fb = m.filterbank();
  ASSERT_EQ(fb.size(), 24U);
  const double bin_hz = 8000.0 / 256;
  const double mel_lo = hz_to_mel(c.min_hz), mel_hi = hz_to_mel(c.max_hz);
  const double first_centre = mel_to_hz(mel_lo + (mel_hi - mel_lo) / 25);
  const double last_centre = mel_to_hz(mel_lo + (mel_hi - mel_lo) * 24 / 25);
  int checked = 0;
  for (std::size_t k = 0; k < fb[0].size(); ++k) {
    double sum = 0.0;
    for (const auto& f : fb) {
      EXPECT_LE(f[k], 1.0F);
      EXPECT_GE(f[k], 0.0F);
      sum += f[k];
    }
    const double hz = k * bin_hz;
    if (hz >= first_centre && hz <= last_centre) {
      EXPECT_NEAR(sum, 1.0, 1e-5) << hz << " Hz";
      ++checked;
    }
    if (hz < c.min_hz || hz > c.max_hz) {
      EXPECT_EQ(sum, 0.0) << hz << " Hz";
    }
  }
  EXPECT_GT(checked, 100);
}

// The definition, evaluated directly in double: pre-emphasis, Hamming, |DFT|^2 over 256 points,
// the filterbank, natural log, orthonormal DCT-II as a cosine sum.
std::vector<double> reference_cepstra(const std::vector<float>& signal, std::size_t start,
                                      const MfccExtractor& m) {
  const auto& c = m.config();
  const int n = m.frame_samples(), nfft = m.fft_size();
  std::vector<double> frame(static_cast<std::size_t>(nfft), 0.0);
  for (int i = 0; i < n; ++i) {
    const std::size_t at = start + static_cast<std::size_t>(i);
    const double prev = at > 0 ? signal[at - 1] : 0.0;
    frame[static_cast<std::size_t>(i)] =
        (signal[at] - c.preemphasis * prev) *
        (0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * i / (n - 1)));
  }
  std::vector<double> power(static_cast<std::size_t>(nfft / 2 + 1));
  for (int k = 0; k <= nfft / 2; ++k) {
    std::complex<double> s = 0.0;
    for (int i = 0; i < nfft; ++i)
      s += frame[static_cast<std::size_t>(i)] *
           std::polar(1.0, -2.0 * std::numbers::pi * k * i / nfft);
    power[static_cast<std::size_t>(k)] = std::norm(s);
  }
  const auto fb = m.filterbank();
  std::vector<double> logmel(fb.size());
  for (std::size_t f = 0; f < fb.size(); ++f) {
    double e = 0.0;
    for (std::size_t k = 0; k < power.size(); ++k) e += fb[f][k] * power[k];
    logmel[f] = std::log(std::max(e, c.log_floor));
  }
  const auto nf = static_cast<double>(fb.size());
  std::vector<double> out;
  for (int q = 1; q <= c.cepstra; ++q) {
    double s = 0.0;
    for (std::size_t j = 0; j < fb.size(); ++j)
      s += logmel[j] * std::cos(std::numbers::pi * q * (static_cast<double>(j) + 0.5) / nf);
    out.push_back(std::sqrt(2.0 / nf) * s);
  }
  return out;
}

TEST(Mfcc, StaticCepstraMatchTheDefinition) {
  MfccExtractor m{MfccConfig{}};
  auto x = noise(2000, 7);
  for (std::size_t i = 0; i < x.size(); ++i)  // plus a vowel-like harmonic series
    for (int h = 1; h <= 10; ++h)
      x[i] += 0.05F / static_cast<float>(h) *
              static_cast<float>(std::sin(2.0 * std::numbers::pi * 150.0 * h * i / 8000.0));
  const FeatureMatrix got = m.compute_static(x);
  ASSERT_EQ(got.rows(), static_cast<Eigen::Index>(m.frame_count(x.size())));
  for (const Eigen::Index t : {0, 5, 17}) {
    const auto want = reference_cepstra(x, static_cast<std::size_t>(t) * 80, m);
    for (int q = 0; q < 19; ++q)
      // float FFT and log against double: agreement to ~1e-4 of the cepstra's scale (~1..10).
      EXPECT_NEAR(got(t, q), want[static_cast<std::size_t>(q)], 2e-3)
          << "frame " << t << " c" << q + 1;
  }
}

// c0 is left out, so a louder talker (a gain on the whole frame: a constant added to every log
// mel energy) gives the same features.
TEST(Mfcc, GainDoesNotChangeTheFeatures) {
  MfccExtractor m{MfccConfig{}};
  const auto x = noise(4000, 11);
  auto y = x;
  for (auto& v : y) v *= 4.0F;
  const FeatureMatrix a = m.compute(x), b = m.compute(y);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-4F);
}

// A vowel-like frame sequence: harmonics of 150 Hz, 1 s.
std::vector<float> vowel(float amplitude = 0.2F) {
  std::vector<float> x(8000);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int h = 1; h <= 20; ++h)
      x[i] += amplitude / static_cast<float>(h) *
              static_cast<float>(
                  std::sin(2.0 * std::numbers::pi * 150.0 * h * static_cast<double>(i) / 8000.0));
  return x;
}

double mean_distance(const FeatureMatrix& a, const FeatureMatrix& b, Eigen::Index from,
                     Eigen::Index to) {
  return (a.middleRows(from, to - from) - b.middleRows(from, to - from)).rowwise().norm().mean();
}

// Flooring each frame's log mel spectrum 30 dB under its peak hides noise 50 dB down.
TEST(Mfcc, DynamicRangeFloorHidesWeakNoise) {
  const auto clean = vowel();
  auto noisy = clean;
  const auto n = noise(noisy.size(), 21, 0.2F * 0.003F);  // ~ -50 dB re the first harmonic
  for (std::size_t i = 0; i < noisy.size(); ++i) noisy[i] += n[i];
  MfccConfig c;
  MfccExtractor plain(c);
  c.dynamic_range_db = 30.0;
  MfccExtractor floored(c);
  const double d_plain = mean_distance(plain.compute(clean), plain.compute(noisy), 0, 90);
  const double d_floor = mean_distance(floored.compute(clean), floored.compute(noisy), 0, 90);
  EXPECT_LT(d_floor, 0.25 * d_plain) << d_floor << " vs " << d_plain;
}

// Stationary noise under speech with pauses: with noise subtraction the speech frames' features
// come closer to the clean ones.
TEST(Mfcc, NoiseSubtractionBringsNoisySpeechCloserToClean) {
  std::vector<float> clean(8000 * 4, 0.0F);
  const auto v = vowel();
  for (int k = 0; k < 4; k += 2)  // speech in seconds 1 and 3, pauses in 0 and 2
    std::copy(v.begin(), v.end(), clean.begin() + (k + 1) * 8000);
  auto noisy = clean;
  const auto n = noise(noisy.size(), 22, 0.02F);
  for (std::size_t i = 0; i < noisy.size(); ++i) noisy[i] += n[i];
  MfccConfig c;
  MfccExtractor plain(c);
  c.noise_window_ms = 1500.0;
  MfccExtractor subtracting(c);
  const auto ref = plain.compute(clean);
  // Frames of the second vowel (3.1 .. 3.9 s): the estimate has seen the pauses before it.
  const double d_plain = mean_distance(ref, plain.compute(noisy), 310, 390);
  const double d_sub = mean_distance(ref, subtracting.compute(noisy), 310, 390);
  EXPECT_LT(d_sub, 0.8 * d_plain) << d_sub << " vs " << d_plain;
  // And the extractor starts afresh for each signal: the same input gives the same features.
  EXPECT_EQ(subtracting.compute(noisy), subtracting.compute(noisy));
}

TEST(Deltas, OfALinearRampAreItsSlopeWithReplicatedEdges) {
  FeatureMatrix ramp(10, 2);
  for (int t = 0; t < 10; ++t) {
    ramp(t, 0) = 3.0F * static_cast<float>(t) + 1.0F;  // slope 3
    ramp(t, 1) = -0.5F * static_cast<float>(t);        // slope -0.5
  }
  const FeatureMatrix d = append_deltas(ramp, 2);
  ASSERT_EQ(d.cols(), 4);
  EXPECT_EQ(d.leftCols(2), ramp);
  for (int t = 2; t < 8; ++t) {
    EXPECT_NEAR(d(t, 2), 3.0F, 1e-5);
    EXPECT_NEAR(d(t, 3), -0.5F, 1e-6);
  }
  // Frame 0 with c[-1] = c[-2] = c[0]: (1 (c1 - c0) + 2 (c2 - c0)) / 10 = (a + 4 a) / 10 = a / 2.
  EXPECT_NEAR(d(0, 2), 1.5F, 1e-5);
  // Frame 1: (1 (c2 - c0) + 2 (c3 - c0)) / 10 = (2 a + 6 a) / 10 = 0.8 a.
  EXPECT_NEAR(d(1, 2), 2.4F, 1e-5);
  EXPECT_NEAR(d(9, 2), 1.5F, 1e-5);
}

TEST(Normalisation, MeanAndVariance) {
  FeatureMatrix x(4, 2);
  x << 1, 10, 2, 20, 3, 30, 6, 40;
  FeatureMatrix cmn = x;
  normalise(cmn, Normalisation::kMean);
  EXPECT_NEAR(cmn.col(0).mean(), 0.0F, 1e-6);
  EXPECT_NEAR(cmn(3, 0), 3.0F, 1e-6);    // 6 - mean 3
  EXPECT_NEAR(cmn(0, 1), -15.0F, 1e-5);  // 10 - 25
  FeatureMatrix cmvn = x;
  normalise(cmvn, Normalisation::kMeanVariance);
  // Column 0: deviations -2 -1 0 3, variance (4 + 1 + 0 + 9) / 4 = 3.5.
  EXPECT_NEAR(cmvn(3, 0), 3.0 / std::sqrt(3.5), 1e-5);
  EXPECT_NEAR(cmvn.col(1).squaredNorm() / 4.0F, 1.0F, 1e-5);
  FeatureMatrix none = x;
  normalise(none, Normalisation::kNone);
  EXPECT_EQ(none, x);
}

TEST(MfccConfig, RefusesABandAboveNyquistNamingTheKey) {
  auto doc = config::load_config_string("features:\n  sample_rate_hz: 8000\n  max_hz: 5000\n",
                                        "speaker.yaml");
  try {
    (void)load_mfcc_config(doc.root().section("features"));
    FAIL() << "accepted max_hz 5000 at 8 kHz";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "features.max_hz");
    EXPECT_EQ(e.line(), 3);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("4000"));
  }
}

}  // namespace
}  // namespace sigtrack::speaker

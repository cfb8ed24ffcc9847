// The features of a recording (speaker/pipeline speech_features): voiced frames only, noise added
// at a requested SNR and synthetic rooms for multi-condition training, and normalisation per
// recording or per talker.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/trained_models.hpp"
#include "sigtrack/speaker/convolution.hpp"

namespace sigtrack::speaker {
namespace {

TEST(SpeechFeatures, NoiseIsAddedAtTheRequestedSnr) {
  const auto files = testing::voice_files(testing::five_voices()[2]);
  ASSERT_FALSE(files.train.empty());
  const auto x = testing::load(files.train[3]);
  for (const double snr : {20.0, 10.0, 0.0}) {
    const auto y = add_noise_at_snr(x, 8000, snr, 7);
    ASSERT_EQ(y.size(), x.size());
    double p = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      p += static_cast<double>(y[i] - x[i]) * (y[i] - x[i]);
    const double noise_rms = std::sqrt(p / static_cast<double>(x.size()));
    // Gaussian noise of tens of thousands of samples: its RMS is within 1 % (0.1 dB) of asked.
    EXPECT_NEAR(20.0 * std::log10(active_speech_rms(x, 8000) / noise_rms), snr, 0.1);
  }
  EXPECT_EQ(add_noise_at_snr(x, 8000, 10.0, 7), add_noise_at_snr(x, 8000, 10.0, 7));  // seeded
}

TEST(SpeechFeatures, ActiveLevelLeavesThePausesOut) {
  std::vector<float> x(16000, 0.0F);
  for (std::size_t i = 0; i < 8000; ++i)
    x[i] = (i % 2 != 0U) ? 0.1F : -0.1F;  // 1 s at 0.1, 1 s silent
  EXPECT_NEAR(active_speech_rms(x, 8000), 0.1, 1e-6);
  EXPECT_EQ(active_speech_rms(std::vector<float>(800, 0.0F), 8000), 0.0);
}

TEST(SpeechFeatures, OnlyVoicedFramesAreKept) {
  const auto cfg = testing::shipped_config();
  SpeechFeatureExtractor ex(cfg.features);
  const auto files = testing::voice_files(testing::five_voices()[0]);
  auto x = testing::load(files.train[5]);
  const auto speech_only = ex.voiced(x, 8000);
  x.insert(x.begin(), 8000 * 2, 0.0F);  // 2 s of digital silence before it
  const auto padded = ex.voiced(x, 8000);
  EXPECT_EQ(padded.total_frames, speech_only.total_frames + 200);
  // The silence adds no voiced frame (the detector's own state may move a frame or two).
  EXPECT_NEAR(static_cast<double>(padded.frames.rows()),
              static_cast<double>(speech_only.frames.rows()), 3.0);
  EXPECT_NEAR(padded.voiced_s, static_cast<double>(padded.frames.rows()) * 0.01, 1e-9);
}

TEST(SpeechFeatures, RecordingsOfATalkerAreNormalisedTogetherOrEachByItself) {
  SpeechFeatureConfig c;
  c.normalisation = Normalisation::kMeanVariance;
  FeatureMatrix a(2, 1), b(2, 1);
  a << 1, 3;  // mean 2
  b << 5, 7;  // mean 6; together: mean 4, variance (9 + 1 + 1 + 9) / 4 = 5
  std::vector<FeatureMatrix> each = {a, b}, together = {a, b};
  c.normalisation_window_ms = 0.0;
  normalise_recordings(each, c);
  EXPECT_NEAR(each[0](0, 0), -1.0, 1e-6);
  EXPECT_NEAR(each[1](1, 0), 1.0, 1e-6);
  c.normalisation_window_ms = 30000.0;
  normalise_recordings(together, c);
  EXPECT_NEAR(together[0](0, 0), (1.0 - 4.0) / std::sqrt(5.0), 1e-6);
  EXPECT_NEAR(together[1](1, 0), (7.0 - 4.0) / std::sqrt(5.0), 1e-6);
}

TEST(SpeechFeatures, ConvolutionIsLinearConvolution) {
  const std::vector<float> x = {1.0F, 2.0F, 3.0F}, h = {1.0F, -1.0F};
  const auto y = convolve(x, h);
  const std::vector<float> want = {1.0F, 1.0F, 1.0F, -3.0F};  // by hand
  ASSERT_EQ(y.size(), want.size());
  for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(y[i], want[i], 1e-5);  // float FFT
  EXPECT_TRUE(convolve({}, h).empty());
}

// Energy of h[from, to) in dB.
double energy_db(const std::vector<float>& h, std::size_t from, std::size_t to) {
  double e = 0.0;
  for (std::size_t i = from; i < to; ++i) e += static_cast<double>(h[i]) * h[i];
  return 10.0 * std::log10(e);
}

TEST(SpeechFeatures, SyntheticRoomResponseDecaysAtItsRt60) {
  constexpr int kRate = 8000;
  const auto h = synthetic_room_response(kRate, 1.0, 3.0, 11);
  ASSERT_EQ(h.size(), 8000U);  // rt60 long
  EXPECT_EQ(h[0], 1.0F);       // the direct sound
  // The tail holds 3 dB less energy than the direct sound (unit energy).
  EXPECT_NEAR(energy_db(h, 1, h.size()), -3.0, 1e-3);
  // 60 dB per rt60: 0.4 s apart, 800-sample stretches differ by 24 dB (Gaussian samples: an
  // 800-sample energy is within ~0.5 dB of its expectation; 1.5 dB leaves room).
  EXPECT_NEAR(energy_db(h, 800, 1600) - energy_db(h, 4000, 4800), 24.0, 1.5);
  EXPECT_EQ(synthetic_room_response(kRate, 1.0, 3.0, 11), h);  // seeded
  EXPECT_EQ(synthetic_room_response(kRate, 0.0, 3.0, 11), std::vector<float>{1.0F});
}

TEST(SpeechFeatures, TrainingMaterialAddsOneSimulatedRoomPerCopy) {
  const auto cfg = testing::shipped_config();
  const auto files = testing::voice_files(testing::five_voices()[1]);
  ASSERT_GE(files.train.size(), 4U);
  AugmentationConfig a;
  a.copies = 2;
  TrainingMaterial m(cfg.features, a, 5);
  SpeechFeatureExtractor ex(cfg.features);
  std::vector<FeatureMatrix> clean;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto x = testing::load(files.train[i]);
    m.add(x, 8000);
    clean.push_back(ex.voiced(x, 8000).frames);
  }
  normalise_recordings(clean, cfg.features);
  const auto out = m.take();
  ASSERT_EQ(out.size(), 12U);  // 4 clean, then 4 per copy
  for (std::size_t i = 0; i < 4; ++i) EXPECT_TRUE(out[i].isApprox(clean[i]));
  // A room with noise changes the frames (the VAD keeps fewer or others: compare the means).
  EXPECT_GT((out[4].colwise().mean() - out[0].colwise().mean()).norm(), 0.1);
  EXPECT_FALSE(out[4].rows() == out[8].rows() && out[4].isApprox(out[8]));  // two rooms
}

}  // namespace
}  // namespace sigtrack::speaker

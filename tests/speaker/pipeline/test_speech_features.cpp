// The features of a recording (speaker/pipeline speech_features): voiced frames only, noise added
// at a requested SNR for multi-condition training, and normalisation per recording or per talker.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/trained_models.hpp"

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

}  // namespace
}  // namespace sigtrack::speaker

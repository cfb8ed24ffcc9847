// Speaker identification accuracy on recorded speech (issue 6, "Accuracy"): the five distinct
// Asterisk voices, trained on the first 5 minutes of each and tested on 1 s and 2 s windows of
// voiced speech from the rest (never on training audio); Allison in Spanish; the open-set equal
// error rate of unknown-speaker rejection with one voice left out of training. The models are
// made once for the program (support/trained_models.hpp) with the shipped config/speaker.yaml.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/trained_models.hpp"

namespace sigtrack::speaker {
namespace {

using testing::five_voices;
using testing::TrainedModels;

struct Tally {
  int windows = 0;
  int correct = 0;
  double p_correct_sum = 0.0;  // reliability of the answer when right
  double p_wrong_sum = 0.0;    // ... and when wrong
  double accuracy() const { return windows > 0 ? static_cast<double>(correct) / windows : 0.0; }
};

// Closed set: the best enrolled speaker, whatever the open-set decision.
Tally closed_set(int frames, int only_voice = -1) {
  auto& m = TrainedModels::get();
  const SpeakerIdentifier id(m.database(), m.config().identification);
  Tally all;
  for (std::size_t v = 0; v < five_voices().size(); ++v) {
    if (only_voice >= 0 && static_cast<int>(v) != only_voice) continue;
    Tally t;
    for (const auto& w : testing::windows(m.voice(v).test, frames, m.config().features)) {
      const auto r = id.identify(w);
      const bool ok =
          r.best_enrolled >= 0 &&
          id.names()[static_cast<std::size_t>(r.best_enrolled)] == five_voices()[v].name;
      double p = 0.0;
      for (const auto& h : r.n_best)
        if (h.name != kUnknownSpeaker) {
          p = h.probability;
          break;
        }
      ++t.windows;
      t.correct += ok ? 1 : 0;
      (ok ? t.p_correct_sum : t.p_wrong_sum) += p;
    }
    std::printf("[accuracy %d ms] %-10s %5d windows, %.2f %% correct\n", frames * 10,
                five_voices()[v].name.c_str(), t.windows, 100.0 * t.accuracy());
    all.windows += t.windows;
    all.correct += t.correct;
    all.p_correct_sum += t.p_correct_sum;
    all.p_wrong_sum += t.p_wrong_sum;
  }
  std::printf(
      "[accuracy %d ms] all        %5d windows, %.2f %% correct; mean reliability %.3f "
      "when right, %.3f when wrong\n",
      frames * 10, all.windows, 100.0 * all.accuracy(),
      all.p_correct_sum / std::max(1, all.correct),
      all.p_wrong_sum / std::max(1, all.windows - all.correct));
  return all;
}

TEST(SpeakerAccuracy, TrainingAndTestAudioNeverOverlap) {
  for (const auto& v : five_voices()) {
    const auto f = testing::voice_files(v);
    ASSERT_FALSE(f.train.empty()) << v.folder;
    ASSERT_FALSE(f.test.empty()) << v.folder;
    EXPECT_GE(f.train_s, 300.0) << v.name << ": 5 minutes to train on";
    EXPECT_GE(f.test_s, 600.0) << v.name << ": at least 10 minutes to test on";
    for (const auto& p : f.test)
      EXPECT_EQ(std::find(f.train.begin(), f.train.end(), p), f.train.end()) << p;
  }
}

// Issue 6: closed-set accuracy >= 95 % on 1 s windows.
TEST(SpeakerAccuracy, ClosedSetOneSecond) {
  const auto t = closed_set(100);
  ASSERT_GT(t.windows, 2000);  // ~10 minutes of voiced speech per voice
  EXPECT_GE(t.accuracy(), 0.95);
  // The reliability means something: higher when the answer is right.
  EXPECT_GT(t.p_correct_sum / std::max(1, t.correct),
            t.p_wrong_sum / std::max(1, t.windows - t.correct));
}

// Issue 6: closed-set accuracy >= 98 % on 2 s windows.
TEST(SpeakerAccuracy, ClosedSetTwoSeconds) {
  const auto t = closed_set(200);
  ASSERT_GT(t.windows, 1000);
  EXPECT_GE(t.accuracy(), 0.98);
}

// The Spanish Allison files (never trained on: the English ones enrolled her) are Allison.
TEST(SpeakerAccuracy, SpanishAllisonIsAllison) {
  auto& m = TrainedModels::get();
  const SpeakerIdentifier id(m.database(), m.config().identification);
  SpeechFeatureExtractor ex(m.config().features);
  const auto files = testing::voice_files(testing::kSpanishAllison, 0.0);  // all of it is test
  ASSERT_GT(files.test.size(), 100U);
  std::vector<FeatureMatrix> voiced;
  for (const auto& p : files.test) voiced.push_back(ex.voiced(testing::load(p), 8000).frames);
  for (const int frames : {100, 200}) {
    int n = 0, allison = 0;
    std::map<std::string, int> confusions;
    for (const auto& w : testing::windows(voiced, frames, m.config().features)) {
      const auto r = id.identify(w);
      const auto& name = id.names()[static_cast<std::size_t>(r.best_enrolled)];
      ++n;
      if (name == "Allison")
        ++allison;
      else
        ++confusions[name];
    }
    std::string conf;
    for (const auto& [k, c] : confusions) conf += " " + k + ":" + std::to_string(c);
    std::printf("[spanish %d ms] %d windows, %.2f %% Allison; others:%s\n", frames * 10, n,
                100.0 * allison / std::max(1, n), conf.c_str());
    ASSERT_GT(n, 500);
    // Another language moves the features (other phonemes), so less than the English accuracy:
    // measured 83.8 % at 1 s and 94.1 % at 2 s (June, the other North American woman, takes
    // most of the rest); the bounds are a few points under (deterministic models and data).
    // Training in simulated rooms too (enrolment.augmentation, for the 90 % in a room)
    // cost ~4 points at 1 s here (88.1 % without it).
    EXPECT_GE(static_cast<double>(allison) / n, frames == 100 ? 0.81 : 0.92) << frames;
  }
}

// Open set: each voice in turn is left out of training (background model and enrolment); its
// windows are impostor trials, the other voices' windows target trials; the score of a window is
// its best enrolled speaker's mean LLR. Reports the pooled equal error rate and the error rates
// at the shipped threshold.
TEST(SpeakerAccuracy, OpenSetEqualErrorRate) {
  auto& m = TrainedModels::get();
  const auto& cfg = m.config();
  for (const int frames : {100, 200}) {
    std::vector<double> targets, impostors;
    for (std::size_t out = 0; out < five_voices().size(); ++out) {
      const SpeakerIdentifier id(m.database(static_cast<int>(out)), cfg.identification);
      for (std::size_t v = 0; v < five_voices().size(); ++v) {
        for (const auto& w : testing::windows(m.voice(v).test, frames, cfg.features)) {
          const double best = id.llr_per_frame(w).maxCoeff();
          (v == out ? impostors : targets).push_back(best);
        }
      }
    }
    double th = 0.0;
    const double eer = testing::equal_error_rate(targets, impostors, &th);
    const double t0 = cfg.identification.unknown_llr_threshold;
    const double frr = static_cast<double>(std::count_if(targets.begin(), targets.end(),
                                                         [&](double s) { return s < t0; })) /
                       static_cast<double>(targets.size());
    const double far = static_cast<double>(std::count_if(impostors.begin(), impostors.end(),
                                                         [&](double s) { return s >= t0; })) /
                       static_cast<double>(impostors.size());
    std::printf(
        "[open set %d ms] %zu target, %zu impostor windows: EER %.2f %% at a mean LLR of "
        "%.3f; at the shipped threshold %.3f: %.2f %% of known talkers rejected, %.2f %% "
        "of unknown ones accepted\n",
        frames * 10, targets.size(), impostors.size(), 100.0 * eer, th, t0, 100.0 * frr,
        100.0 * far);
    // The issue asks for the figure, not a bound: measured 18.0 % (1 s) and 11.3 % (2 s) (15.8 %
    // and 9.4 % before training in simulated rooms too); the bounds are a few points above and
    // fail if rejection stops working (chance is 50 %).
    EXPECT_LT(eer, frames == 100 ? 0.21 : 0.14) << frames;
  }
}

// Fast scoring (the 5 best background components per frame, Reynolds 2000) decides as exact
// scoring does on speech.
TEST(SpeakerAccuracy, TopFiveScoringDecidesAsExactScoring) {
  auto& m = TrainedModels::get();
  IdentificationConfig exact_cfg = m.config().identification;
  exact_cfg.top_c = 0;
  const SpeakerIdentifier fast(m.database(), m.config().identification),
      exact(m.database(), exact_cfg);
  int n = 0, same = 0;
  for (std::size_t v = 0; v < five_voices().size(); ++v) {
    const auto w = testing::windows(m.voice(v).test, 100, m.config().features);
    for (std::size_t i = 0; i < w.size(); i += 4) {  // every fourth window: 1250 in all
      ++n;
      same += fast.identify(w[i]).best_enrolled == exact.identify(w[i]).best_enrolled ? 1 : 0;
    }
  }
  std::printf("[top-5] %d of %d decisions as exact scoring\n", same, n);
  // Reynolds reports no loss; 1 % of flips would already show in the accuracy.
  EXPECT_GE(same, static_cast<int>(0.99 * n));
}

}  // namespace
}  // namespace sigtrack::speaker

#pragma once
// The models the accuracy tests share, made once per test program (function-local statics):
// features of the five Asterisk voices (training: the files in each voice's first 5 minutes;
// testing: the rest), the background model on all five and the five MAP-adapted speakers, and
// for the open-set test one set per left-out voice (background model and speakers from the other
// four only: the left-out voice is never seen). Settings: the shipped config/speaker.yaml.
// Header-only; links sigtrack::speaker_pipeline and sigtrack::sim_audio.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/speaker/enrolment.hpp"
#include "sigtrack/speaker/identifier.hpp"
#include "sigtrack/speaker/speaker_config.hpp"
#include "sigtrack/speaker/speech_features.hpp"
#include "voices.hpp"

namespace sigtrack::speaker::testing {

inline fs::path source_dir() {
  const char* s = std::getenv("SIGTRACK_SOURCE_DIR");
  return s != nullptr ? fs::path(s) : fs::path(SIGTRACK_TEST_SOURCE_DIR);
}

// config/speaker.yaml as shipped, plus `overrides`, plus (for experiments: the figures of
// speaker/README.md) $SIGTRACK_SPEAKER_TEST_OVERRIDES, "key=value key=value ...".
inline SpeakerConfig shipped_config(const std::vector<config::Override>& overrides = {}) {
  auto doc = config::load_config_file(source_dir() / "config/speaker.yaml");
  doc.apply_overrides(overrides);
  if (const char* env = std::getenv("SIGTRACK_SPEAKER_TEST_OVERRIDES")) {
    std::istringstream in(env);
    std::string kv;
    while (in >> kv) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) continue;
      doc.apply_override(kv.substr(0, eq), kv.substr(eq + 1));
      std::printf("[config] %s\n", kv.c_str());
    }
  }
  const auto root = doc.root();
  const double cycle_ms = root.section("node").get<double>("cycle_ms", 200.0);
  return load_speaker_config(root.section("speaker"), cycle_ms);
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct VoiceFeatures {
  // One per training recording and condition (clean, then each simulated room), normalised.
  std::vector<FeatureMatrix> train;
  double train_voiced_s = 0.0;
  std::vector<FeatureMatrix> test;  // one per held-out recording, voiced frames, not normalised
  double test_voiced_s = 0.0;
};

class TrainedModels {
 public:
  static TrainedModels& get() {
    static TrainedModels m;
    return m;
  }

  const SpeakerConfig& config() const { return config_; }
  double hop_s() const { return config_.features.mfcc.hop_ms / 1000.0; }

  const VoiceFeatures& voice(std::size_t v) {
    std::lock_guard lock(mu_);
    return voice_locked(v);
  }

  // Background model and speakers from the voices not excluded (-1: all five).
  const SpeakerDatabase& database(int excluded = -1) {
    std::lock_guard lock(mu_);
    auto it = dbs_.find(excluded);
    if (it != dbs_.end()) return it->second;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<FeatureMatrix> pooled;
    for (std::size_t v = 0; v < five_voices().size(); ++v) {
      if (static_cast<int>(v) == excluded) continue;
      const auto& f = voice_locked(v);
      pooled.insert(pooled.end(), f.train.begin(), f.train.end());
    }
    SpeakerDatabase db;
    db.feature_signature = feature_signature(config_.features);
    EmReport report;
    db.ubm = train_background_model(pooled, config_.background, hop_s(), &report);
    const double ubm_s = seconds_since(t0);
    for (std::size_t v = 0; v < five_voices().size(); ++v) {
      if (static_cast<int>(v) == excluded) continue;
      db.speakers.push_back(enrol_speaker(five_voices()[v].name, *db.ubm, voice_locked(v).train,
                                          config_.enrolment, hop_s(),
                                          voice_locked(v).train_voiced_s));
    }
    std::printf(
        "[models] background model (%d Gaussians, %d EM iterations) %.1f s, speakers "
        "%.1f s%s\n",
        db.ubm->components(), report.iterations, ubm_s, seconds_since(t0) - ubm_s,
        excluded >= 0
            ? (", without " + five_voices()[static_cast<std::size_t>(excluded)].name).c_str()
            : "");
    return dbs_.emplace(excluded, std::move(db)).first->second;
  }

 private:
  TrainedModels() : config_(shipped_config()), extractor_(config_.features) {}

  const VoiceFeatures& voice_locked(std::size_t v) {
    auto it = voices_.find(v);
    if (it != voices_.end()) return it->second;
    const auto t0 = std::chrono::steady_clock::now();
    const auto files = voice_files(five_voices()[v]);
    VoiceFeatures f;
    // Clean and (enrolment.augmentation) in simulated rooms, each normalised as a stream.
    TrainingMaterial material(config_.features, config_.enrolment.augmentation, 1 + 1000 * v);
    for (const auto& p : files.train) material.add(load(p), 8000);
    f.train_voiced_s = material.voiced_s();
    f.train = material.take();
    for (const auto& p : files.test) {
      auto vf = extractor_.voiced(load(p), 8000);
      f.test_voiced_s += vf.voiced_s;
      f.test.push_back(std::move(vf.frames));
    }
    std::printf(
        "[models] %s: %zu training files (%.0f s, %.0f s voiced), %zu test files (%.0f "
        "s, %.0f s voiced), features in %.1f s\n",
        five_voices()[v].name.c_str(), files.train.size(), files.train_s, f.train_voiced_s,
        files.test.size(), files.test_s, f.test_voiced_s, seconds_since(t0));
    return voices_.emplace(v, std::move(f)).first->second;
  }

  std::mutex mu_;
  SpeakerConfig config_;
  SpeechFeatureExtractor extractor_;
  std::map<std::size_t, VoiceFeatures> voices_;
  std::map<int, SpeakerDatabase> dbs_;
};

// Consecutive non-overlapping windows of `frames` voiced frames over a voice's held-out
// recordings in order (a window may span two prompts of the same talker), each normalised as the
// pipeline normalises its window: over itself, or (normalisation_window_ms > 0) with the
// statistics of the voiced speech that came before it and itself, normalisation_window_ms of it.
inline std::vector<FeatureMatrix> windows(const std::vector<FeatureMatrix>& recordings, int frames,
                                          const SpeechFeatureConfig& features) {
  const FeatureMatrix all = pool_frames(recordings);
  const auto history = static_cast<Eigen::Index>(
      std::lround(features.normalisation_window_ms / features.mfcc.hop_ms));
  std::vector<FeatureMatrix> out;
  for (Eigen::Index s = 0; s + frames <= all.rows(); s += frames) {
    FeatureMatrix w = all.middleRows(s, frames);
    if (history > 0 && features.normalisation != Normalisation::kNone) {
      const Eigen::Index from =
          std::max<Eigen::Index>(0, s + frames - std::max<Eigen::Index>(history, frames));
      const Eigen::MatrixXd h = all.middleRows(from, s + frames - from).cast<double>();
      const Eigen::RowVectorXd mean = h.colwise().mean();
      w.rowwise() -= mean.cast<float>();
      if (features.normalisation == Normalisation::kMeanVariance) {
        const Eigen::RowVectorXd sd =
            ((h.rowwise() - mean).array().square().colwise().mean()).cwiseMax(1e-12).sqrt();
        w.array().rowwise() /= sd.cast<float>().array();
      }
    } else {
      normalise(w, features.normalisation);
    }
    out.push_back(std::move(w));
  }
  return out;
}

// Equal error rate of accept/reject by score: the rate where the share of target scores below
// the threshold equals the share of impostor scores at or above it (interpolated).
inline double equal_error_rate(std::vector<double> targets, std::vector<double> impostors,
                               double* threshold = nullptr) {
  std::sort(targets.begin(), targets.end());
  std::sort(impostors.begin(), impostors.end());
  std::vector<double> cands = targets;
  cands.insert(cands.end(), impostors.begin(), impostors.end());
  std::sort(cands.begin(), cands.end());
  double best_gap = 2.0, eer = 1.0;
  for (const double th : cands) {
    const double frr = static_cast<double>(std::lower_bound(targets.begin(), targets.end(), th) -
                                           targets.begin()) /
                       static_cast<double>(targets.size());
    const double far =
        static_cast<double>(impostors.end() -
                            std::lower_bound(impostors.begin(), impostors.end(), th)) /
        static_cast<double>(impostors.size());
    if (std::abs(frr - far) < best_gap) {
      best_gap = std::abs(frr - far);
      eer = 0.5 * (frr + far);
      if (threshold != nullptr) *threshold = th;
    }
  }
  return eer;
}

}  // namespace sigtrack::speaker::testing

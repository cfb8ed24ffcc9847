#pragma once
// Making the models (Reynolds et al. 2000): the background model by EM on the pooled speech of
// many recordings, and each enrolled speaker by MAP adaptation of its means to that speaker's
// speech. Inputs are the normalised voiced frames of each recording (SpeechFeatureExtractor).
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/speaker/gmm.hpp"
#include "sigtrack/speaker/speaker_config.hpp"
#include "sigtrack/speaker/speaker_database.hpp"

namespace sigtrack::speaker {

// Too little speech: says how much there was and how much is needed.
class NotEnoughSpeech : public std::runtime_error {
 public:
  NotEnoughSpeech(const std::string& what, double have_s, double need_s)
      : std::runtime_error(what), have_s_(have_s), need_s_(need_s) {}
  double have_s() const { return have_s_; }
  double need_s() const { return need_s_; }

 private:
  double have_s_;
  double need_s_;
};

// Stacks recordings' frames.
FeatureMatrix pool_frames(const std::vector<FeatureMatrix>& recordings);
// At most max_frames rows, taken evenly (deterministic).
FeatureMatrix subsample_frames(const FeatureMatrix& x, int max_frames);

// EM on the pooled frames (subsampled to config.max_frames). Throws NotEnoughSpeech when the
// frames are too few for the mixture (2 frames per parameter).
DiagonalGmm train_background_model(const std::vector<FeatureMatrix>& recordings,
                                   const BackgroundModelConfig& config, double hop_s,
                                   EmReport* report = nullptr);

// MAP-adapts the background model to a speaker. Throws NotEnoughSpeech when the speaker's
// voiced speech, `speech_s` (< 0: the recordings' frames x hop_s; with multi-condition training
// the clean copies' only), is less than config.min_speech_s.
EnrolledSpeaker enrol_speaker(std::string name, const DiagonalGmm& ubm,
                              const std::vector<FeatureMatrix>& recordings,
                              const EnrolmentConfig& config, double hop_s, double speech_s = -1.0);

}  // namespace sigtrack::speaker

#pragma once
// Who is talking in a window of voiced speech (paper 2 §3.3): the speaker whose model gives the
// largest likelihood L(i) of Eq. (7), with "a list of 5-best speakers with reliability factor".
//
// Scores are log-likelihood ratios against the background model, LLR_i = log L(i) - log L(UBM)
// (Reynolds 2000), so a window nobody enrolled matches can be called "unknown": the best mean
// per-frame LLR below unknown_llr_threshold. The reliability of each hypothesis is its posterior
// over the enrolled speakers and "unknown" (equal priors):
//   P(i) = exp(s LLR_i) / (exp(s T theta) + sum_j exp(s LLR_j))
// with s = posterior_scale, T frames and theta the threshold, so "unknown" wins the posterior
// exactly when the window is rejected.
#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/speaker/feature_matrix.hpp"
#include "sigtrack/speaker/speaker_config.hpp"
#include "sigtrack/speaker/speaker_database.hpp"
#include "sigtrack/speaker/speaker_scorer.hpp"

namespace sigtrack::speaker {

inline constexpr std::string_view kUnknownSpeaker = "unknown";

struct SpeakerHypothesis {
  std::string name;  // an enrolled speaker or kUnknownSpeaker
  double probability = 0.0;
  double llr_per_frame = 0.0;  // unknown: the threshold
};

struct Identification {
  std::vector<SpeakerHypothesis> n_best;  // best first, at most n_best entries
  bool unknown = true;                    // the best hypothesis is "unknown"
  int best_enrolled = -1;                 // index into the speakers (closed-set answer), -1: none
  std::size_t frames = 0;
};

class SpeakerIdentifier {
 public:
  // Throws std::invalid_argument when the database has no background model.
  SpeakerIdentifier(const SpeakerDatabase& db, const IdentificationConfig& config);

  const std::vector<std::string>& names() const { return names_; }
  const IdentificationConfig& config() const { return config_; }
  int components() const { return scorer_.ubm().components(); }
  // The window's frames, already normalised.
  Identification identify(const FeatureMatrix& window) const;
  // Mean per-frame LLR of each enrolled speaker.
  Eigen::VectorXd llr_per_frame(const FeatureMatrix& window) const;

 private:
  IdentificationConfig config_;
  std::vector<std::string> names_;
  SpeakerScorer scorer_;
};

}  // namespace sigtrack::speaker

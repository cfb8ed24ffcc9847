#pragma once
// Scores frames against many speaker models that share the background model's weights and
// variances (MAP-adapted means), as log-likelihood ratios against the background model:
//   LLR_s(x) = log p(x | speaker s) - log p(x | UBM).
// Fast scoring (Reynolds 2000, §3.2.2): for each frame the C best background components are
// found, and each speaker model is evaluated on those C only (an adapted component stays close
// to its background component, so the others add almost nothing). top_c = 0 or >= M is exact.
#include <vector>

#include "sigtrack/speaker/gmm.hpp"

namespace sigtrack::speaker {

class SpeakerScorer {
 public:
  // Every element of speaker_means is M x D like ubm.means. Throws std::invalid_argument
  // otherwise.
  SpeakerScorer(const DiagonalGmm& ubm, std::vector<Eigen::MatrixXf> speaker_means, int top_c);

  std::size_t speakers() const { return speaker_means_.size(); }
  int top_c() const { return top_c_; }
  const DiagonalGmm& ubm() const { return ubm_; }

  // T x S: LLR of each frame for each speaker.
  Eigen::MatrixXf frame_llrs(const FeatureMatrix& x) const;
  // S: the sum over frames (log of the ratio of Eq. (7)'s likelihoods).
  Eigen::VectorXd llr_sums(const FeatureMatrix& x) const;

 private:
  DiagonalGmm ubm_;
  GmmEvaluator ubm_eval_;
  std::vector<Eigen::MatrixXf> speaker_means_;
  std::vector<GmmEvaluator> exact_;  // top_c_ == 0 only
  Eigen::MatrixXf inv_var_;          // M x D
  Eigen::VectorXf log_norm_;         // M: log w_j - (D log 2 pi + sum log var_j) / 2
  int top_c_ = 0;
};

}  // namespace sigtrack::speaker

#include "sigtrack/speaker/speaker_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sigtrack::speaker {

SpeakerScorer::SpeakerScorer(const DiagonalGmm& ubm, std::vector<Eigen::MatrixXf> speaker_means,
                             int top_c)
    : ubm_(ubm), ubm_eval_(ubm), speaker_means_(std::move(speaker_means)) {
  const int m = ubm.components();
  const int d = ubm.dims();
  top_c_ = top_c <= 0 || top_c >= m ? 0 : top_c;
  for (std::size_t s = 0; s < speaker_means_.size(); ++s) {
    const auto& mu = speaker_means_[s];
    if (mu.rows() != m || mu.cols() != d)
      throw std::invalid_argument("speaker model " + std::to_string(s) + " has means " +
                                  std::to_string(mu.rows()) + "x" + std::to_string(mu.cols()) +
                                  ", the background model " + std::to_string(m) + "x" +
                                  std::to_string(d));
    if (!mu.allFinite())
      throw std::invalid_argument("speaker model " + std::to_string(s) +
                                  " has a mean that is not finite");
    if (top_c_ == 0) {
      DiagonalGmm g = ubm;
      g.means = mu;
      exact_.emplace_back(g);
    }
  }
  inv_var_ = ubm.variances.cwiseInverse();
  log_norm_.resize(m);
  for (int j = 0; j < m; ++j)
    log_norm_(j) =
        static_cast<float>(std::log(static_cast<double>(ubm.weights(j))) -
                           0.5 * (d * std::log(2.0 * std::numbers::pi) +
                                  ubm.variances.row(j).cast<double>().array().log().sum()));
}

Eigen::MatrixXf SpeakerScorer::frame_llrs(const FeatureMatrix& x) const {
  const auto frames = x.rows();
  const auto n_spk = static_cast<Eigen::Index>(speaker_means_.size());
  const Eigen::MatrixXf ubm_ld = ubm_eval_.component_log_densities(x);
  const Eigen::VectorXf ubm_ll = log_sum_exp_rows(ubm_ld);
  Eigen::MatrixXf out(frames, n_spk);
  if (top_c_ == 0) {
    for (Eigen::Index s = 0; s < n_spk; ++s)
      out.col(s) = exact_[static_cast<std::size_t>(s)].frame_log_likelihoods(x) - ubm_ll;
    return out;
  }
  const int m = ubm_.components();
  std::vector<int> idx(static_cast<std::size_t>(m));
  std::vector<float> ld(static_cast<std::size_t>(top_c_));
  for (Eigen::Index t = 0; t < frames; ++t) {
    std::iota(idx.begin(), idx.end(), 0);
    std::nth_element(idx.begin(), idx.begin() + top_c_ - 1, idx.end(),
                     [&](int a, int b) { return ubm_ld(t, a) > ubm_ld(t, b); });
    const auto xt = x.row(t);
    for (Eigen::Index s = 0; s < n_spk; ++s) {
      const auto& mu = speaker_means_[static_cast<std::size_t>(s)];
      float mx = -std::numeric_limits<float>::infinity();
      for (int c = 0; c < top_c_; ++c) {
        const int j = idx[static_cast<std::size_t>(c)];
        const float q = ((xt - mu.row(j)).array().square() * inv_var_.row(j).array()).sum();
        ld[static_cast<std::size_t>(c)] = log_norm_(j) - 0.5F * q;
        mx = std::max(mx, ld[static_cast<std::size_t>(c)]);
      }
      float sum = 0.0F;
      for (const float v : ld) sum += std::exp(v - mx);
      out(t, s) = mx + std::log(sum) - ubm_ll(t);
    }
  }
  return out;
}

Eigen::VectorXd SpeakerScorer::llr_sums(const FeatureMatrix& x) const {
  if (x.rows() == 0) return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(speakers()));
  return frame_llrs(x).cast<double>().colwise().sum().transpose();
}

}  // namespace sigtrack::speaker

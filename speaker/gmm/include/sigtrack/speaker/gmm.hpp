#pragma once
// Gaussian mixture models with diagonal covariances (paper 2 §3.3, Eqs. (6)-(7)):
//   L(i) = prod_k sum_j W(i,j) N(i,j,k)
// computed in the log domain, log L(i) = sum_k log sum_j exp(log W(i,j) + log N(i,j,k)).
//
// Training is the standard of text-independent speaker recognition since Reynolds, Quatieri &
// Dunn 2000 ("Speaker verification using adapted Gaussian mixture models", DSP 10): one
// universal background model (UBM) trained by EM on many speakers' speech, and each enrolled
// speaker's model made from it by MAP adaptation of the means (their Eqs. (11)-(14)), so every
// speaker shares the UBM's weights and variances and unknown talkers can be rejected by the
// likelihood ratio against the UBM.
//
// EM here is our own on Eigen rather than OpenCV's cv::ml::EM because MAP adaptation and
// scoring need the background model's frame posteriors and sufficient statistics in bulk
// (cv::ml::EM gives posteriors one sample at a time, in double, and hides its variance floor);
// written as matrix products it is a few dozen lines and far faster. tests/speaker/gmm compares
// it with cv::ml::EM on the same data.
#include <cstdint>
#include <vector>

#include "sigtrack/speaker/feature_matrix.hpp"

namespace sigtrack::speaker {

struct DiagonalGmm {
  Eigen::VectorXf weights;    // M, positive, sum 1
  Eigen::MatrixXf means;      // M x D
  Eigen::MatrixXf variances;  // M x D, positive

  int components() const { return static_cast<int>(weights.size()); }
  int dims() const { return static_cast<int>(means.cols()); }
  // Throws std::invalid_argument naming what is wrong (shapes, a weight or variance <= 0 or
  // not finite, weights not summing to 1 within 1e-3).
  void validate() const;
};

// Evaluates one GMM on many frames with two matrix products (the model is preprocessed once).
class GmmEvaluator {
 public:
  explicit GmmEvaluator(const DiagonalGmm& gmm);

  int components() const { return static_cast<int>(constant_.size()); }
  int dims() const { return static_cast<int>(half_inv_var_.rows()); }
  // T x M: log(W_j N_j(x_t)).
  Eigen::MatrixXf component_log_densities(const FeatureMatrix& x) const;
  // T: log sum_j W_j N_j(x_t).
  Eigen::VectorXf frame_log_likelihoods(const FeatureMatrix& x) const;
  // log L of Eq. (7): the sum over frames.
  double log_likelihood(const FeatureMatrix& x) const;

 private:
  Eigen::MatrixXf half_inv_var_;  // D x M: -1 / (2 var)
  Eigen::MatrixXf mean_inv_var_;  // D x M: mean / var
  Eigen::RowVectorXf constant_;   // M
};

// log sum exp of each row (T x M -> T).
Eigen::VectorXf log_sum_exp_rows(const Eigen::MatrixXf& log_values);

struct EmConfig {
  int components = 32;       // M
  int iterations = 20;       // at the full size, at most
  int split_iterations = 4;  // after each split
  double tolerance = 1e-4;   // stop when the mean frame log-likelihood gains less (nats)
  // Variances are kept above this fraction of the data's own variance in each dimension
  // (Reynolds 2000 floors variances; without it a component can collapse onto a few frames).
  double variance_floor = 0.01;
  double split_offset = 0.2;  // a split moves the two means +-this many standard deviations
};

struct EmReport {
  int iterations = 0;                   // EM iterations in all
  std::vector<double> log_likelihoods;  // mean frame log-likelihood after each iteration
  int reseeded = 0;                     // components that lost all their frames and were re-split
};

// EM from one Gaussian by binary splitting (the heaviest components are split until there are
// M; a few EM iterations after each split; then EM to convergence): deterministic, no random
// initialisation. Throws std::invalid_argument with fewer than 2 frames per parameter of a
// component (T < 2 M (2D + 1)).
DiagonalGmm train_gmm(const FeatureMatrix& x, const EmConfig& config, EmReport* report = nullptr);

// One EM iteration in place; returns the mean frame log-likelihood before it.
double em_iteration(DiagonalGmm& gmm, const FeatureMatrix& x, const Eigen::RowVectorXf& var_floor,
                    int* reseeded = nullptr);

struct MapConfig {
  double relevance_factor = 16.0;  // r of Reynolds 2000, Eq. (14); their value
};

// Occupancy n_j = sum_t P(j|x_t) and first-order statistic sum_t P(j|x_t) x_t under `ubm`
// (Reynolds 2000, Eqs. (9)-(10)).
struct SufficientStatistics {
  Eigen::VectorXd occupancy;    // M
  Eigen::MatrixXd first_order;  // M x D
};
SufficientStatistics sufficient_statistics(const DiagonalGmm& ubm, const FeatureMatrix& x);

// Reynolds 2000, Eqs. (11)-(14), means only (their best): alpha_j = n_j / (n_j + r),
// mu_j' = alpha_j E_j(x) + (1 - alpha_j) mu_j.
Eigen::MatrixXf map_adapt_means(const DiagonalGmm& ubm, const SufficientStatistics& stats,
                                const MapConfig& config);
Eigen::MatrixXf map_adapt_means(const DiagonalGmm& ubm, const FeatureMatrix& x,
                                const MapConfig& config);

}  // namespace sigtrack::speaker

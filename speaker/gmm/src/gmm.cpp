#include "sigtrack/speaker/gmm.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sigtrack::speaker {

void DiagonalGmm::validate() const {
  const auto m = weights.size();
  if (m == 0) throw std::invalid_argument("GMM has no components");
  if (means.rows() != m || variances.rows() != m || variances.cols() != means.cols() ||
      means.cols() == 0)
    throw std::invalid_argument("GMM shapes disagree: " + std::to_string(m) + " weights, means " +
                                std::to_string(means.rows()) + "x" + std::to_string(means.cols()) +
                                ", variances " + std::to_string(variances.rows()) + "x" +
                                std::to_string(variances.cols()));
  if (!weights.allFinite() || (weights.array() <= 0.0F).any())
    throw std::invalid_argument("GMM has a weight that is not positive and finite");
  if (std::abs(weights.cast<double>().sum() - 1.0) > 1e-3)
    throw std::invalid_argument("GMM weights sum to " + std::to_string(weights.sum()) + ", not 1");
  if (!means.allFinite()) throw std::invalid_argument("GMM has a mean that is not finite");
  if (!variances.allFinite() || (variances.array() <= 0.0F).any())
    throw std::invalid_argument("GMM has a variance that is not positive and finite");
}

GmmEvaluator::GmmEvaluator(const DiagonalGmm& gmm) {
  gmm.validate();
  const int m = gmm.components();
  const int d = gmm.dims();
  const Eigen::ArrayXXd var = gmm.variances.cast<double>().array();
  const Eigen::ArrayXXd mean = gmm.means.cast<double>().array();
  half_inv_var_ = (-0.5 / var).matrix().transpose().cast<float>();
  mean_inv_var_ = (mean / var).matrix().transpose().cast<float>();
  constant_.resize(m);
  for (int j = 0; j < m; ++j) {
    const double c = std::log(static_cast<double>(gmm.weights(j))) -
                     0.5 * (d * std::log(2.0 * std::numbers::pi) + var.row(j).log().sum() +
                            (mean.row(j).square() / var.row(j)).sum());
    constant_(j) = static_cast<float>(c);
  }
}

Eigen::MatrixXf GmmEvaluator::component_log_densities(const FeatureMatrix& x) const {
  if (x.cols() != half_inv_var_.rows())
    throw std::invalid_argument("features have " + std::to_string(x.cols()) +
                                " coefficients, the GMM " + std::to_string(half_inv_var_.rows()));
  // -(x - mu)^2 / (2 var) expanded: x^2 (-1/2var) + x (mu/var) + const.
  Eigen::MatrixXf out = x.array().square().matrix() * half_inv_var_;
  out.noalias() += x * mean_inv_var_;
  out.rowwise() += constant_;
  return out;
}

Eigen::VectorXf log_sum_exp_rows(const Eigen::MatrixXf& v) {
  Eigen::VectorXf out(v.rows());
  for (Eigen::Index t = 0; t < v.rows(); ++t) {
    const float mx = v.row(t).maxCoeff();
    out(t) = mx + std::log((v.row(t).array() - mx).exp().sum());
  }
  return out;
}

Eigen::VectorXf GmmEvaluator::frame_log_likelihoods(const FeatureMatrix& x) const {
  return log_sum_exp_rows(component_log_densities(x));
}

double GmmEvaluator::log_likelihood(const FeatureMatrix& x) const {
  return frame_log_likelihoods(x).cast<double>().sum();
}

}  // namespace sigtrack::speaker

#include <algorithm>
#include <stdexcept>
#include <string>

#include "sigtrack/speaker/gmm.hpp"

namespace sigtrack::speaker {

SufficientStatistics sufficient_statistics(const DiagonalGmm& ubm, const FeatureMatrix& x) {
  const GmmEvaluator eval(ubm);
  SufficientStatistics s;
  s.occupancy = Eigen::VectorXd::Zero(ubm.components());
  s.first_order = Eigen::MatrixXd::Zero(ubm.components(), ubm.dims());
  // In chunks, so minutes of speech never make a frames x components matrix at once.
  constexpr Eigen::Index kChunk = 4096;
  for (Eigen::Index start = 0; start < x.rows(); start += kChunk) {
    const Eigen::Index n = std::min(kChunk, x.rows() - start);
    const FeatureMatrix chunk = x.middleRows(start, n);
    Eigen::MatrixXf post = eval.component_log_densities(chunk);
    for (Eigen::Index t = 0; t < n; ++t) {
      const float mx = post.row(t).maxCoeff();
      post.row(t) = (post.row(t).array() - mx).exp();
      post.row(t) /= post.row(t).sum();
    }
    const Eigen::MatrixXd p = post.cast<double>();
    s.occupancy += p.colwise().sum().transpose();
    s.first_order.noalias() += p.transpose() * chunk.cast<double>();
  }
  return s;
}

Eigen::MatrixXf map_adapt_means(const DiagonalGmm& ubm, const SufficientStatistics& s,
                                const MapConfig& c) {
  if (c.relevance_factor < 0.0)
    throw std::invalid_argument("MAP: relevance factor must be >= 0, got " +
                                std::to_string(c.relevance_factor));
  Eigen::MatrixXf out = ubm.means;
  for (int j = 0; j < ubm.components(); ++j) {
    const double n = s.occupancy(j);
    if (n <= 0.0) continue;                             // no data: the background mean stays
    const double alpha = n / (n + c.relevance_factor);  // Eq. (14)
    const Eigen::RowVectorXd expected = s.first_order.row(j) / n;                      // Eq. (10)
    out.row(j) = (alpha * expected + (1.0 - alpha) * ubm.means.row(j).cast<double>())  // Eq. (12)
                     .cast<float>();
  }
  return out;
}

Eigen::MatrixXf map_adapt_means(const DiagonalGmm& ubm, const FeatureMatrix& x,
                                const MapConfig& c) {
  return map_adapt_means(ubm, sufficient_statistics(ubm, x), c);
}

}  // namespace sigtrack::speaker

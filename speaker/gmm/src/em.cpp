#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/speaker/gmm.hpp"

namespace sigtrack::speaker {

namespace {

// Splits component j into j and a new last component, means +- offset standard deviations.
void split(DiagonalGmm& g, int j, double offset) {
  const int m = g.components();
  const int d = g.dims();
  g.weights.conservativeResize(m + 1);
  g.means.conservativeResize(m + 1, d);
  g.variances.conservativeResize(m + 1, d);
  const Eigen::RowVectorXf step =
      static_cast<float>(offset) * g.variances.row(j).array().sqrt().matrix();
  g.weights(j) *= 0.5F;
  g.weights(m) = g.weights(j);
  g.variances.row(m) = g.variances.row(j);
  g.means.row(m) = g.means.row(j) - step;
  g.means.row(j) += step;
}

// Indices of the n heaviest components, heaviest first.
std::vector<int> heaviest(const Eigen::VectorXf& w, int n) {
  std::vector<int> idx(static_cast<std::size_t>(w.size()));
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return w(a) > w(b); });
  idx.resize(static_cast<std::size_t>(n));
  return idx;
}

}  // namespace

double em_iteration(DiagonalGmm& g, const FeatureMatrix& x, const Eigen::RowVectorXf& var_floor,
                    int* reseeded) {
  const GmmEvaluator eval(g);
  Eigen::MatrixXf post = eval.component_log_densities(x);  // T x M, becomes P(j | x_t)
  double total = 0.0;
  for (Eigen::Index t = 0; t < post.rows(); ++t) {
    const float mx = post.row(t).maxCoeff();
    post.row(t) = (post.row(t).array() - mx).exp();
    const float s = post.row(t).sum();
    post.row(t) /= s;
    total += static_cast<double>(mx) + std::log(static_cast<double>(s));
  }
  const auto frames = static_cast<double>(x.rows());
  const Eigen::MatrixXd p = post.cast<double>();
  const Eigen::MatrixXd xd = x.cast<double>();
  const Eigen::VectorXd n = p.colwise().sum().transpose();
  const Eigen::MatrixXd s1 = p.transpose() * xd;
  const Eigen::MatrixXd s2 = p.transpose() * xd.array().square().matrix();
  const int m = g.components();
  // A component with fewer frames than it has parameters is dead: it is replaced by a split
  // of the heaviest one below.
  const double min_occupancy = 2.0 * x.cols() + 1.0;
  std::vector<int> dead;
  for (int j = 0; j < m; ++j) {
    if (n(j) < min_occupancy) {
      dead.push_back(j);
      continue;
    }
    g.weights(j) = static_cast<float>(n(j) / frames);
    const Eigen::RowVectorXd mu = s1.row(j) / n(j);
    const Eigen::RowVectorXd var = s2.row(j) / n(j) - mu.array().square().matrix();
    g.means.row(j) = mu.cast<float>();
    g.variances.row(j) = var.cast<float>().cwiseMax(var_floor);
  }
  for (const int j : dead) {
    // Take over half of the heaviest live component.
    int h = -1;
    for (int k = 0; k < m; ++k) {
      if (std::find(dead.begin(), dead.end(), k) != dead.end()) continue;
      if (h < 0 || g.weights(k) > g.weights(h)) h = k;
    }
    if (h < 0) throw std::runtime_error("EM: every component lost its frames");
    const Eigen::RowVectorXf step = 0.2F * g.variances.row(h).array().sqrt().matrix();
    g.weights(h) *= 0.5F;
    g.weights(j) = g.weights(h);
    g.variances.row(j) = g.variances.row(h);
    g.means.row(j) = g.means.row(h) + step;
    g.means.row(h) -= step;
  }
  g.weights /= g.weights.sum();
  if (reseeded != nullptr) *reseeded += static_cast<int>(dead.size());
  return total / frames;
}

DiagonalGmm train_gmm(const FeatureMatrix& x, const EmConfig& c, EmReport* report) {
  if (c.components < 1) throw std::invalid_argument("EM: need at least one component");
  const auto d = x.cols();
  const auto need = 2 * static_cast<Eigen::Index>(c.components) * (2 * d + 1);
  if (d == 0 || x.rows() < need)
    throw std::invalid_argument("EM: " + std::to_string(x.rows()) + " frames are too few for " +
                                std::to_string(c.components) + " Gaussians of " +
                                std::to_string(d) + " dimensions (need " + std::to_string(need) +
                                ")");
  if (!x.allFinite()) throw std::invalid_argument("EM: the features hold a NaN or infinity");
  const Eigen::MatrixXd xd = x.cast<double>();
  const Eigen::RowVectorXd mean = xd.colwise().mean();
  const Eigen::RowVectorXd var =
      (xd.rowwise() - mean).array().square().colwise().mean().matrix().cwiseMax(1e-12);
  const Eigen::RowVectorXf floor = (c.variance_floor * var).cast<float>();

  DiagonalGmm g;
  g.weights = Eigen::VectorXf::Ones(1);
  g.means = mean.cast<float>();
  g.variances = var.cast<float>().cwiseMax(floor);
  EmReport local;
  EmReport& r = report != nullptr ? *report : local;
  r = EmReport{};
  auto iterate = [&] {
    r.log_likelihoods.push_back(em_iteration(g, x, floor, &r.reseeded));
    ++r.iterations;
  };
  while (g.components() < c.components) {
    const int n_split = std::min(g.components(), c.components - g.components());
    for (const int j : heaviest(g.weights, n_split)) split(g, j, c.split_offset);
    for (int i = 0; i < c.split_iterations; ++i) iterate();
  }
  double previous = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < c.iterations; ++i) {
    iterate();
    const double ll = r.log_likelihoods.back();
    if (ll - previous < c.tolerance) break;
    previous = ll;
  }
  g.validate();
  return g;
}

}  // namespace sigtrack::speaker

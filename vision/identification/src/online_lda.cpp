#include "sigtrack/vision/online_lda.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sigtrack::vision {
namespace {

// Eigen's solvers order eigenvalues ascending; the model keeps them descending.
void descending(const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& es, int keep,
                Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  const auto n = static_cast<int>(es.eigenvalues().size());
  values.resize(keep);
  vectors.resize(n, keep);
  for (int i = 0; i < keep; ++i) {
    values(i) = std::max(0.0, es.eigenvalues()(n - 1 - i));
    vectors.col(i) = es.eigenvectors().col(n - 1 - i);
  }
}

void check_config(const OnlineLdaConfig& c) {
  if (c.max_pca_components < 1) throw std::invalid_argument("OnlineLda: max_pca_components < 1");
  if (c.max_basis_vectors < c.max_pca_components) {
    throw std::invalid_argument("OnlineLda: max_basis_vectors must be >= max_pca_components");
  }
}

}  // namespace

OnlineLda::OnlineLda(int dims, OnlineLdaConfig config) : dims_(dims), config_(config) {
  if (dims < 1) throw std::invalid_argument("OnlineLda: dims must be >= 1");
  check_config(config_);
  mean_ = Eigen::VectorXd::Zero(dims_);
  basis_.resize(dims_, std::min(config_.max_basis_vectors + 8, dims_));
  rotation_.resize(0, 0);
}

int OnlineLda::find_class(const std::string& label) const {
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    if (classes_[i].label == label) return static_cast<int>(i);
  }
  return -1;
}

void OnlineLda::append_basis_vector(const Eigen::VectorXd& unit) {
  if (q_ == basis_.cols()) {
    const Eigen::Index grown = std::max<Eigen::Index>(2 * q_, config_.max_basis_vectors + 8);
    basis_.conservativeResize(Eigen::NoChange, std::min<Eigen::Index>(grown, dims_));
  }
  basis_.col(q_) = unit;
  ++q_;
  rotation_.conservativeResize(q_, Eigen::NoChange);
  rotation_.row(q_ - 1).setZero();
  mean_coeffs_.conservativeResize(q_);
  mean_coeffs_(q_ - 1) = unit.dot(mean_);
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    class_mean_coeffs_[c].conservativeResize(q_);
    class_mean_coeffs_[c](q_ - 1) = unit.dot(class_means_[c]);
  }
}

void OnlineLda::compress_basis() {
  // B <- B R, re-orthonormalised (rounding drifts over many rotations), R <- I. The coefficients
  // of the means are recomputed from the means themselves, so they stay exact.
  const Eigen::MatrixXd b = basis() * rotation_;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(b);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(b.rows(), b.cols());
  // Keep each column's sign (QR may flip it), so the components stay the model's components.
  for (Eigen::Index j = 0; j < q.cols(); ++j) {
    if (q.col(j).dot(b.col(j)) < 0) q.col(j) = -q.col(j);
  }
  q_ = q.cols();
  basis_.leftCols(q_) = q;
  rotation_ = Eigen::MatrixXd::Identity(q_, q_);
  mean_coeffs_ = basis().transpose() * mean_;
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    class_mean_coeffs_[c] = basis().transpose() * class_means_[c];
  }
}

void OnlineLda::add_class_sample(const std::string& label, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& coeffs) {
  const int c = find_class(label);
  if (c < 0) {
    classes_.push_back({label, 1});
    class_means_.push_back(x);
    class_mean_coeffs_.push_back(coeffs);
    return;
  }
  const auto i = static_cast<std::size_t>(c);
  const double nc = static_cast<double>(classes_[i].samples);
  class_means_[i] += (x - class_means_[i]) / (nc + 1.0);
  class_mean_coeffs_[i] += (coeffs - class_mean_coeffs_[i]) / (nc + 1.0);
  ++classes_[i].samples;
}

void OnlineLda::add(const std::string& label, const Eigen::VectorXd& x) {
  add(std::vector<std::string>{label}, Eigen::MatrixXd(x));
}

void OnlineLda::add(const std::vector<std::string>& labels, const Eigen::MatrixXd& samples) {
  if (samples.rows() != dims_) {
    throw std::invalid_argument("OnlineLda::add: samples have " + std::to_string(samples.rows()) +
                                " values, the model " + std::to_string(dims_));
  }
  if (static_cast<Eigen::Index>(labels.size()) != samples.cols()) {
    throw std::invalid_argument("OnlineLda::add: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(samples.cols()) + " samples");
  }
  const auto k = samples.cols();
  if (k == 0) return;
  solved_ = false;
  if (samples_ == 0) mean_ = samples.col(0);
  const double n = static_cast<double>(samples_);
  const double kd = static_cast<double>(k);
  const Eigen::VectorXd block_mean = samples.rowwise().mean();
  // Merging a block into the scatter (Hall et al. 1998, 2000):
  //   S_new = S + sum_i (x_i - m_b)(x_i - m_b)^T + n k / (n + k) (m_b - m)(m_b - m)^T = S + E E^T.
  Eigen::MatrixXd e(dims_, k + 1);
  e.leftCols(k) = samples.colwise() - block_mean;
  e.col(k) = std::sqrt(n * kd / (n + kd)) * (block_mean - mean_);
  const double scale = std::max(e.colwise().norm().maxCoeff(), 1e-300);
  const double tol = config_.new_direction_tolerance * scale;
  // Coefficients in B and the part outside B (Gram-Schmidt twice: once is not enough in
  // floating point when a column lies almost in B).
  Eigen::MatrixXd u = basis().transpose() * e;
  Eigen::MatrixXd h = e - basis() * u;
  {
    const Eigen::MatrixXd du = basis().transpose() * h;
    h -= basis() * du;
    u += du;
  }
  // New basis vectors: an orthonormal basis of the residuals, by rank-revealing QR.
  if (h.norm() > tol && q_ < dims_) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(h);
    const Eigen::MatrixXd q_full = qr.householderQ() * Eigen::MatrixXd::Identity(dims_, k + 1);
    const Eigen::MatrixXd r = qr.matrixR().template triangularView<Eigen::Upper>();
    Eigen::Index rank = 0;
    while (rank < std::min<Eigen::Index>(k + 1, dims_ - q_) && std::abs(r(rank, rank)) > tol) {
      ++rank;
    }
    Eigen::MatrixXd fresh = q_full.leftCols(rank);
    fresh -= basis() * (basis().transpose() * fresh);  // stay orthogonal to B in floating point
    for (Eigen::Index j = 0; j < rank; ++j) {
      for (Eigen::Index i = 0; i < j; ++i)
        fresh.col(j) -= fresh.col(i).dot(fresh.col(j)) * fresh.col(i);
      const double len = fresh.col(j).norm();
      fresh.col(j) /= len;
    }
    const Eigen::MatrixXd coeffs = fresh.transpose() * h;  // rank x (k + 1)
    for (Eigen::Index j = 0; j < rank; ++j) append_basis_vector(fresh.col(j));
    u.conservativeResize(q_, Eigen::NoChange);
    u.bottomRows(rank) = coeffs;
  }
  // Incremental eigenanalysis in the basis of the p components plus the part of E off them
  // (orthonormalised in B coordinates): diag(Lambda, 0) + V V^T, a small symmetric problem.
  const auto p = static_cast<Eigen::Index>(eigenvalues_.size());
  const Eigen::MatrixXd a = rotation_.transpose() * u;  // p x (k + 1)
  const Eigen::MatrixXd g = u - rotation_ * a;          // q x (k + 1), orthogonal to R
  Eigen::MatrixXd g_basis(q_, 0);
  Eigen::MatrixXd g_coeffs(0, k + 1);
  if (g.norm() > tol) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(g);
    const Eigen::Index max_rank = std::min<Eigen::Index>(k + 1, q_);
    const Eigen::MatrixXd q_full = qr.householderQ() * Eigen::MatrixXd::Identity(q_, max_rank);
    const Eigen::MatrixXd r = qr.matrixR().template triangularView<Eigen::Upper>();
    Eigen::Index rank = 0;
    while (rank < max_rank && std::abs(r(rank, rank)) > tol) ++rank;
    g_basis = q_full.leftCols(rank);
    if (p > 0) g_basis -= rotation_ * (rotation_.transpose() * g_basis);
    for (Eigen::Index j = 0; j < rank; ++j) {
      for (Eigen::Index i = 0; i < j; ++i) {
        g_basis.col(j) -= g_basis.col(i).dot(g_basis.col(j)) * g_basis.col(i);
      }
      g_basis.col(j).normalize();
    }
    g_coeffs = g_basis.transpose() * g;
  }
  const Eigen::Index s = g_basis.cols();
  const Eigen::Index m = p + s;
  if (m > 0) {
    Eigen::MatrixXd v(m, k + 1);
    v.topRows(p) = a;
    v.bottomRows(s) = g_coeffs;
    Eigen::MatrixXd small = v * v.transpose();
    small.diagonal().head(p) += eigenvalues_;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(small);
    if (es.info() != Eigen::Success) throw std::runtime_error("OnlineLda: eigen update failed");
    const int keep = static_cast<int>(std::min<Eigen::Index>(m, config_.max_pca_components));
    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;
    descending(es, keep, values, vectors);
    Eigen::MatrixXd extended(q_, m);
    extended.leftCols(p) = rotation_;
    extended.rightCols(s) = g_basis;
    rotation_ = extended * vectors;
    eigenvalues_ = std::move(values);
  }
  // Means: exact running updates, sample by sample for the classes.
  const Eigen::VectorXd block_coeffs = basis().transpose() * block_mean;
  for (Eigen::Index i = 0; i < k; ++i) {
    add_class_sample(labels[static_cast<std::size_t>(i)], samples.col(i), u.col(i) + block_coeffs);
  }
  mean_ += kd / (n + kd) * (block_mean - mean_);
  mean_coeffs_ += kd / (n + kd) * (block_coeffs - mean_coeffs_);
  samples_ += static_cast<std::size_t>(k);
  if (q_ > config_.max_basis_vectors) compress_basis();
}

OnlineLda OnlineLda::fit(int dims, OnlineLdaConfig config, const std::vector<std::string>& labels,
                         const Eigen::MatrixXd& samples) {
  if (samples.rows() != dims) {
    throw std::invalid_argument("OnlineLda::fit: samples have " + std::to_string(samples.rows()) +
                                " rows, dims is " + std::to_string(dims));
  }
  if (static_cast<Eigen::Index>(labels.size()) != samples.cols()) {
    throw std::invalid_argument("OnlineLda::fit: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(samples.cols()) + " samples");
  }
  OnlineLda m(dims, config);
  const auto n = samples.cols();
  if (n == 0) return m;
  m.samples_ = static_cast<std::size_t>(n);
  m.mean_ = samples.rowwise().mean();
  const Eigen::MatrixXd centred = samples.colwise() - m.mean_;
  // Eigenvectors of the total scatter X X^T from the small Gram matrix X^T X (N x N).
  const Eigen::MatrixXd gram = centred.transpose() * centred;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gram);
  if (es.info() != Eigen::Success) throw std::runtime_error("OnlineLda::fit: eigen failed");
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  descending(es, static_cast<int>(n), values, vectors);
  int p = 0;
  const double floor = values.size() > 0 ? config.min_relative_eigenvalue * values(0) : 0.0;
  while (p < values.size() && p < config.max_pca_components && values(p) > floor &&
         values(p) > 0.0) {
    ++p;
  }
  m.eigenvalues_ = values.head(p);
  m.basis_ = centred * vectors.leftCols(p) * values.head(p).cwiseSqrt().cwiseInverse().asDiagonal();
  m.q_ = p;
  m.rotation_ = Eigen::MatrixXd::Identity(p, p);
  m.mean_coeffs_ = m.basis().transpose() * m.mean_;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& label = labels[static_cast<std::size_t>(i)];
    int c = m.find_class(label);
    if (c < 0) {
      m.classes_.push_back({label, 0});
      m.class_means_.push_back(Eigen::VectorXd::Zero(dims));
      c = static_cast<int>(m.classes_.size()) - 1;
    }
    m.class_means_[static_cast<std::size_t>(c)] += samples.col(i);
    ++m.classes_[static_cast<std::size_t>(c)].samples;
  }
  for (std::size_t c = 0; c < m.classes_.size(); ++c) {
    m.class_means_[c] /= static_cast<double>(m.classes_[c].samples);
    m.class_mean_coeffs_.push_back(m.basis().transpose() * m.class_means_[c]);
  }
  m.solve();
  return m;
}

void OnlineLda::solve() {
  const auto classes = static_cast<Eigen::Index>(classes_.size());
  const auto q = q_;
  solved_ = true;
  const auto p = static_cast<int>(eigenvalues_.size());
  int p_use = 0;
  const double floor = p > 0 ? config_.min_relative_eigenvalue * eigenvalues_(0) : 0.0;
  while (p_use < p && eigenvalues_(p_use) > floor && eigenvalues_(p_use) > 0.0) ++p_use;
  const auto n = static_cast<double>(samples_);
  const double within_dof = n - static_cast<double>(classes);
  const bool lda = classes >= 2 && within_dof >= 1.0;
  discriminant_ = lda;
  // Fisherfaces: at most N - C components, so the within-class scatter is not singular in them.
  if (lda) p_use = std::min(p_use, static_cast<int>(within_dof));
  if (p_use == 0) {
    projection_.resize(0, q);
    centres_.resize(0, classes);
    return;
  }
  const Eigen::MatrixXd rp = rotation_.leftCols(p_use);
  const Eigen::VectorXd whiten = eigenvalues_.head(p_use).cwiseSqrt().cwiseInverse();
  // Class means in the total-scatter-whitened PCA space.
  Eigen::MatrixXd means(p_use, classes);
  for (Eigen::Index c = 0; c < classes; ++c) {
    means.col(c) = whiten.cwiseProduct(
        rp.transpose() * (class_mean_coeffs_[static_cast<std::size_t>(c)] - mean_coeffs_));
  }
  Eigen::MatrixXd to_space;  // discriminant coordinates from whitened PCA coordinates
  if (lda) {
    Eigen::MatrixXd m = means;
    for (Eigen::Index c = 0; c < classes; ++c) {
      m.col(c) *= std::sqrt(static_cast<double>(classes_[static_cast<std::size_t>(c)].samples));
    }
    // S_b = M M^T: its eigenvectors are M E / sigma for the eigenpairs (E, sigma^2) of M^T M.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m.transpose() * m);
    if (es.info() != Eigen::Success) throw std::runtime_error("OnlineLda: LDA solve failed");
    Eigen::VectorXd lambda;
    Eigen::MatrixXd e;
    descending(es, static_cast<int>(classes), lambda, e);
    int l = 0;
    const int l_max = std::min(static_cast<int>(classes) - 1, p_use);
    const double tiny = 1e-12 * std::max(1.0, lambda.size() > 0 ? lambda(0) : 0.0);
    while (l < l_max && lambda(l) > tiny) ++l;
    to_space.resize(l, p_use);
    for (int i = 0; i < l; ++i) {
      const double sigma = std::sqrt(lambda(i));
      const Eigen::VectorXd axis = m * e.col(i) / sigma;
      // Total scatter along the axis is 1 (whitened); between-class lambda, within 1 - lambda.
      const double within =
          std::max(1.0 - std::min(lambda(i), 1.0), config_.min_within_class_fraction);
      const double scale = std::sqrt(within_dof / within);
      to_space.row(i) = scale * axis.transpose();
    }
  } else {
    // No within-class statistics yet (one person, or one sample each): whitened PCA space with
    // the total covariance, scatter / (N - 1).
    to_space = std::sqrt(std::max(n - 1.0, 1.0)) * Eigen::MatrixXd::Identity(p_use, p_use);
  }
  projection_ = to_space * whiten.asDiagonal() * rp.transpose();
  centres_ = to_space * means;
}

Eigen::VectorXd OnlineLda::project(const Eigen::VectorXd& x) const {
  if (!solved_) throw std::logic_error("OnlineLda::project: solve() after add()");
  if (x.size() != dims_) {
    throw std::invalid_argument("OnlineLda::project: sample has " + std::to_string(x.size()) +
                                " values, the model " + std::to_string(dims_));
  }
  if (projection_.rows() == 0) return Eigen::VectorXd(0);
  return projection_ * (basis().transpose() * x - mean_coeffs_);
}

std::vector<double> OnlineLda::squared_distances(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd z = project(x);
  std::vector<double> d2(classes_.size());
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    const double d =
        z.size() > 0 ? (z - centres_.col(static_cast<Eigen::Index>(c))).squaredNorm() : 0.0;
    d2[c] = d / (1.0 + 1.0 / static_cast<double>(classes_[c].samples));
  }
  return d2;
}

}  // namespace sigtrack::vision

// Online LDA against an independent Fisherfaces computed here the textbook way (PCA by SVD of
// the centred data to N - C dimensions, then the generalized eigenproblem S_b v = lambda S_w v),
// and the online updates (one by one, in blocks) against the batch model.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/vision/online_lda.hpp"

namespace sigtrack::vision {
namespace {

struct Data {
  Eigen::MatrixXd x;
  std::vector<std::string> labels;
};

// C classes of n samples in D dimensions: class means far apart along a few directions, noise of
// different size per dimension (so the PCA has a spectrum to get right).
Data make_data(int dims, int classes, int per_class, unsigned mean_seed, unsigned noise_seed = 0) {
  std::mt19937 rng(mean_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Data d;
  d.x.resize(dims, classes * per_class);
  std::vector<Eigen::VectorXd> means;
  for (int c = 0; c < classes; ++c) {
    Eigen::VectorXd m(dims);
    for (int i = 0; i < dims; ++i) m(i) = 3.0 * normal(rng);
    means.push_back(m);
  }
  if (noise_seed != 0) rng.seed(noise_seed);
  int k = 0;
  for (int s = 0; s < per_class; ++s) {
    for (int c = 0; c < classes; ++c) {  // interleaved: the online model sees classes grow
      for (int i = 0; i < dims; ++i) d.x(i, k) = means[c](i) + normal(rng) * (1.0 + 0.05 * i);
      d.labels.push_back("c" + std::to_string(c));
      ++k;
    }
  }
  return d;
}

// Textbook Fisherfaces: squared distances of `probe` to each class (in first-appearance order),
// in the within-class-whitened discriminant space, divided by (1 + 1/n_c).
std::vector<double> reference_distances(const Data& d, const Eigen::VectorXd& probe) {
  std::vector<std::string> names;
  std::vector<int> cls;
  for (const auto& l : d.labels) {
    auto it = std::find(names.begin(), names.end(), l);
    if (it == names.end()) {
      names.push_back(l);
      it = names.end() - 1;
    }
    cls.push_back(static_cast<int>(it - names.begin()));
  }
  const int n = static_cast<int>(d.x.cols());
  const int c = static_cast<int>(names.size());
  const Eigen::VectorXd mu = d.x.rowwise().mean();
  const Eigen::MatrixXd xc = d.x.colwise() - mu;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(xc, Eigen::ComputeThinU);
  const int p = n - c;
  const Eigen::MatrixXd u = svd.matrixU().leftCols(p);
  const Eigen::MatrixXd y = u.transpose() * xc;
  std::vector<Eigen::VectorXd> ym(c, Eigen::VectorXd::Zero(p));
  std::vector<int> count(c, 0);
  for (int i = 0; i < n; ++i) {
    ym[cls[i]] += y.col(i);
    ++count[cls[i]];
  }
  for (int k = 0; k < c; ++k) ym[k] /= count[k];
  Eigen::MatrixXd sw = Eigen::MatrixXd::Zero(p, p), sb = Eigen::MatrixXd::Zero(p, p);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd e = y.col(i) - ym[cls[i]];
    sw += e * e.transpose();
  }
  for (int k = 0; k < c; ++k) sb += count[k] * ym[k] * ym[k].transpose();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(sb, sw);
  // The C - 1 largest (ascending order): normalised so v^T S_w v = 1, i.e. within-class
  // variance 1 / (N - C) along v; scaling by sqrt(N - C) whitens it.
  const Eigen::MatrixXd v = ges.eigenvectors().rightCols(c - 1) * std::sqrt(double(n - c));
  const Eigen::VectorXd z = v.transpose() * (u.transpose() * (probe - mu));
  std::vector<double> out;
  for (int k = 0; k < c; ++k) {
    const Eigen::VectorXd zk = v.transpose() * ym[k];
    out.push_back((z - zk).squaredNorm() / (1.0 + 1.0 / count[k]));
  }
  return out;
}

OnlineLdaConfig exact_config() {
  OnlineLdaConfig cfg;
  cfg.max_pca_components = 1000;  // no truncation: the online model must be exact
  cfg.max_basis_vectors = 1000;
  cfg.min_within_class_fraction = 0.0;  // the textbook has no regularisation
  return cfg;
}

void expect_same_distances(const std::vector<double>& want, const std::vector<double>& got,
                           const char* what) {
  ASSERT_EQ(want.size(), got.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    // Rounding only: every path solves the same equations in double precision.
    EXPECT_NEAR(got[i], want[i], 1e-7 * (1.0 + want[i])) << what << ", class " << i;
  }
}

TEST(OnlineLda, BatchModelIsTextbookFisherfaces) {
  const Data d = make_data(60, 4, 8, 1);
  const auto m = OnlineLda::fit(60, exact_config(), d.labels, d.x);
  EXPECT_EQ(m.dimensions(), 3) << "C - 1 discriminant dimensions";
  EXPECT_TRUE(m.discriminant());
  EXPECT_EQ(m.classes().size(), 4u);
  const Data probes = make_data(60, 4, 2, 99);
  for (int i = 0; i < probes.x.cols(); ++i) {
    expect_same_distances(reference_distances(d, probes.x.col(i)),
                          m.squared_distances(probes.x.col(i)), "batch");
  }
}

TEST(OnlineLda, OneByOneAndBlocksGiveTheBatchModel) {
  const Data d = make_data(60, 4, 8, 2);
  OnlineLda one(60, exact_config());
  for (int i = 0; i < d.x.cols(); ++i) one.update(d.labels[i], d.x.col(i));
  OnlineLda blocks(60, exact_config());
  for (int i = 0; i < d.x.cols(); i += 3) {
    const int k = std::min<int>(3, static_cast<int>(d.x.cols()) - i);
    blocks.add(std::vector<std::string>(d.labels.begin() + i, d.labels.begin() + i + k),
               d.x.middleCols(i, k));
  }
  blocks.solve();
  const auto batch = OnlineLda::fit(60, exact_config(), d.labels, d.x);
  // Same scatter: the eigenvalues agree (relative rounding).
  ASSERT_EQ(one.pca_components(), batch.pca_components());
  for (int j = 0; j < batch.pca_components(); ++j) {
    EXPECT_NEAR(one.pca_eigenvalues()(j), batch.pca_eigenvalues()(j),
                1e-8 * batch.pca_eigenvalues()(0));
    EXPECT_NEAR(blocks.pca_eigenvalues()(j), batch.pca_eigenvalues()(j),
                1e-8 * batch.pca_eigenvalues()(0));
  }
  const Data probes = make_data(60, 4, 2, 98);
  for (int i = 0; i < probes.x.cols(); ++i) {
    const auto want = reference_distances(d, probes.x.col(i));
    expect_same_distances(want, one.squared_distances(probes.x.col(i)), "one by one");
    expect_same_distances(want, blocks.squared_distances(probes.x.col(i)), "blocks");
  }
}

TEST(OnlineLda, TruncatedModelKeepsOrthonormalComponentsAndTheLargestVariance) {
  const Data d = make_data(80, 6, 12, 3);
  OnlineLdaConfig cfg;
  cfg.max_pca_components = 12;
  cfg.max_basis_vectors = 20;  // compressed several times over 72 samples
  OnlineLda m(80, cfg);
  for (int i = 0; i < d.x.cols(); ++i) m.update(d.labels[i], d.x.col(i));
  EXPECT_EQ(m.pca_components(), 12);
  EXPECT_LE(m.basis_vectors(), cfg.max_basis_vectors + 1) << "the basis stays bounded";
  const Eigen::MatrixXd u = m.pca_components_matrix();
  EXPECT_LT((u.transpose() * u - Eigen::MatrixXd::Identity(12, 12)).norm(), 1e-9);
  OnlineLdaConfig exact = cfg;
  exact.max_pca_components = 1000;
  exact.max_basis_vectors = 1000;
  const auto batch = OnlineLda::fit(80, exact, d.labels, d.x);
  // Dropping components loses at most their variance (Hall et al. 1998): each kept eigenvalue
  // is within the variance beyond the 12th of the exact one.
  const Eigen::VectorXd& all = batch.pca_eigenvalues();
  const double dropped = all.tail(all.size() - 12).sum();
  for (int j = 0; j < 12; ++j) {
    EXPECT_LE(m.pca_eigenvalues()(j), all(j) * (1 + 1e-9)) << j;
    EXPECT_GE(m.pca_eigenvalues()(j), all(j) - dropped) << j;
  }
  // The class structure lives in the top components: a probe still goes to its own class.
  const Data probes = make_data(80, 6, 3, 3, 77);  // the same means, other noise
  int right = 0;
  for (int i = 0; i < probes.x.cols(); ++i) {
    const auto d2 = m.squared_distances(probes.x.col(i));
    const auto best = std::min_element(d2.begin(), d2.end()) - d2.begin();
    right += m.classes()[static_cast<std::size_t>(best)].label == probes.labels[i];
  }
  EXPECT_EQ(right, probes.x.cols());
}

TEST(OnlineLda, FewSamplesStillGiveASpace) {
  OnlineLda m(10, exact_config());
  Eigen::VectorXd a = Eigen::VectorXd::Zero(10), b = Eigen::VectorXd::Zero(10);
  a(0) = 1.0;
  b(1) = 1.0;
  m.update("a", a);
  EXPECT_EQ(m.dimensions(), 0) << "one sample: no scatter at all";
  m.update("b", b);
  // Two people, one sample each: no within-class scatter, the whitened PCA space is used.
  EXPECT_EQ(m.dimensions(), 1);
  EXPECT_FALSE(m.discriminant());
  const auto d2 = m.squared_distances(a);
  EXPECT_LT(d2[0], d2[1]);
}

TEST(OnlineLda, RefusesWrongSizes) {
  OnlineLda m(10, exact_config());
  EXPECT_THROW(m.add("a", Eigen::VectorXd::Zero(9)), std::invalid_argument);
  EXPECT_THROW((void)OnlineLda::fit(10, exact_config(), {"a"}, Eigen::MatrixXd::Zero(10, 2)),
               std::invalid_argument);
  m.add("a", Eigen::VectorXd::Ones(10));
  EXPECT_THROW((void)m.project(Eigen::VectorXd::Ones(10)), std::logic_error) << "not solved";
  OnlineLdaConfig bad;
  bad.max_basis_vectors = bad.max_pca_components - 1;
  EXPECT_THROW(OnlineLda(10, bad), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::vision

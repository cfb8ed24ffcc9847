#pragma once
// Online LDA (paper 1 §4.2, paper 2 §3.2: "Online LDA [Hiraoka et al., 2000] ... continuously
// updates a subspace on demand with a small amount of computation"): PCA then LDA, as
// Fisherfaces (Belhumeur et al. 1997), kept up to date one labelled sample at a time.
//
// How (ours; the papers give no algorithm):
// - PCA: an eigenspace model of the total scatter (mean, components, eigenvalues, count) updated
//   per sample by incremental eigenanalysis (Hall, Marshall & Martin 1998): the new sample's
//   coefficients and residual give a (p+1) x (p+1) problem, diagonal plus rank one, whose
//   eigenvectors rotate the components; the smallest is dropped beyond max_pca_components.
//   The components are kept as B R: B an orthonormal basis that only grows (one residual
//   direction per sample), R a small rotation, so an update never rotates D-long vectors; B is
//   compressed to B R now and then (max_basis_vectors), which costs D p^2 once per many samples.
// - Class statistics: count, mean (and the mean's coefficients in B), updated exactly.
// - LDA: in the total-scatter-whitened PCA space the Fisher directions are the eigenvectors of
//   the between-class scatter, S_b = M M^T with M = [sqrt(n_c) (m_c - m)] (one column a class),
//   so they come from the C x C matrix M^T M (C = people); maximising between / total is the
//   same as between / within (the eigenvalues map as lambda_w = lambda_t / (1 - lambda_t)).
//   Each discriminant axis is then scaled by the inverse within-class standard deviation
//   (1 - lambda_t) / (N - C), so a genuine face's d^2 to its class mean is about chi-square with
//   L degrees of freedom: what P_v of Eq. (4)/(5) assumes.
// Cost of one update with p components, q basis vectors, C classes, D pixels: O(D q) for the
// projection and residual, O(p^3) for the small eigenproblem, O(q p^2 + q p C + C^3) for the
// re-solve, independent of how many samples were learnt. fit() builds the same model from all
// samples at once (the batch reference, and how a database is loaded).

#include <Eigen/Dense>
#include <cstddef>
#include <string>
#include <vector>

namespace sigtrack::vision {

struct OnlineLdaConfig {
  // PCA components kept (Fisherfaces keeps N - C; the cap bounds the update cost).
  int max_pca_components = 100;
  // B is compressed to the components when it holds this many vectors (>= max_pca_components).
  int max_basis_vectors = 160;
  // A residual direction shorter than this fraction of the sample's deviation is not new.
  double new_direction_tolerance = 1e-8;
  // PCA components whose eigenvalue is below this fraction of the largest are ignored.
  double min_relative_eigenvalue = 1e-10;
  // Within-class variance along a discriminant axis is at least this fraction of its total
  // variance (stops an axis on which the training samples of each class happen to coincide from
  // dominating every distance).
  double min_within_class_fraction = 0.02;
};

// A learnt class (person) of the model.
struct LdaClass {
  std::string label;
  std::size_t samples = 0;
};

class OnlineLda {
 public:
  // `dims`: the length of every sample vector (pixels of a crop).
  OnlineLda(int dims, OnlineLdaConfig config);

  // The batch model of all samples at once (labels[i] for samples.col(i)): the eigenspace of
  // their total scatter computed directly, then the discriminant space. Throws
  // std::invalid_argument for mismatched sizes.
  static OnlineLda fit(int dims, OnlineLdaConfig config, const std::vector<std::string>& labels,
                       const Eigen::MatrixXd& samples);

  // Learns one labelled sample (a new label is a new class); the discriminant space is stale
  // until solve(). Throws std::invalid_argument when x has the wrong length.
  void add(const std::string& label, const Eigen::VectorXd& x);
  // Learns several samples (labels[i] for samples.col(i)) in one eigen update: the same model as
  // adding them one by one, for about the cost of one (a face and its virtual variants).
  void add(const std::vector<std::string>& labels, const Eigen::MatrixXd& samples);
  // Re-solves the discriminant space from the current statistics (cheap: small matrices only).
  void solve();
  // add() then solve(): the online update.
  void update(const std::string& label, const Eigen::VectorXd& x) {
    add(label, x);
    solve();
  }
  bool solved() const { return solved_; }

  // Coordinates of x in the discriminant space (within-class whitened), length dimensions().
  // Requires solved().
  Eigen::VectorXd project(const Eigen::VectorXd& x) const;
  // Squared distance of x to every class centre in the discriminant space, in classes() order,
  // each divided by (1 + 1/n_c) (the class mean is itself an estimate from n_c samples).
  std::vector<double> squared_distances(const Eigen::VectorXd& x) const;

  // True when the space is an LDA space; false before the statistics allow one (one class, or
  // one sample a class), when distances are measured in the whitened PCA space.
  bool discriminant() const { return discriminant_; }
  int dims() const { return dims_; }
  // Dimensions of the discriminant space L (C - 1 when the statistics allow it).
  int dimensions() const { return static_cast<int>(projection_.rows()); }
  int pca_components() const { return static_cast<int>(eigenvalues_.size()); }
  int basis_vectors() const { return static_cast<int>(q_); }
  std::size_t samples() const { return samples_; }
  const std::vector<LdaClass>& classes() const { return classes_; }
  // Index of a class by label, or -1.
  int find_class(const std::string& label) const;
  // The PCA model: eigenvalues of the total scatter (descending) and the components (D x p).
  const Eigen::VectorXd& pca_eigenvalues() const { return eigenvalues_; }
  Eigen::MatrixXd pca_components_matrix() const { return basis() * rotation_; }
  const Eigen::VectorXd& mean() const { return mean_; }

 private:
  // B: the used columns of basis_.
  Eigen::Block<const Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true> basis() const {
    return basis_.leftCols(q_);
  }
  void append_basis_vector(const Eigen::VectorXd& unit);
  void compress_basis();
  void add_class_sample(const std::string& label, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& coeffs);

  int dims_;
  OnlineLdaConfig config_;
  std::size_t samples_ = 0;
  Eigen::VectorXd mean_;         // D
  Eigen::VectorXd mean_coeffs_;  // B^T mean, q
  Eigen::MatrixXd basis_;        // B = the first q_ columns, D x q, orthonormal (more allocated)
  Eigen::Index q_ = 0;
  Eigen::MatrixXd rotation_;     // R, q x p, orthonormal columns
  Eigen::VectorXd eigenvalues_;  // p, descending: eigenvalues of the total scatter
  std::vector<LdaClass> classes_;
  std::vector<Eigen::VectorXd> class_means_;        // D each
  std::vector<Eigen::VectorXd> class_mean_coeffs_;  // B^T m_c, q each
  // Discriminant space: z = projection_ (B^T x - mean_coeffs_); class centres in it.
  Eigen::MatrixXd projection_;  // L x q
  Eigen::MatrixXd centres_;     // L x C
  bool solved_ = false;
  bool discriminant_ = false;
};

}  // namespace sigtrack::vision

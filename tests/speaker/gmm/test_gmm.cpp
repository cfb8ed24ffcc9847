// Diagonal GMMs (speaker/gmm): densities against the formula, EM against a known mixture and
// against OpenCV's cv::ml::EM, MAP adaptation against Reynolds 2000's equations worked by hand,
// and fast (top-C) scoring against exact scoring.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/ml.hpp>
#include <random>

#include "sigtrack/speaker/gmm.hpp"
#include "sigtrack/speaker/speaker_scorer.hpp"

namespace sigtrack::speaker {
namespace {

DiagonalGmm make_gmm(std::vector<float> w, std::vector<std::vector<float>> mu,
                     std::vector<std::vector<float>> var) {
  DiagonalGmm g;
  const auto m = static_cast<Eigen::Index>(w.size());
  const auto d = static_cast<Eigen::Index>(mu[0].size());
  g.weights.resize(m);
  g.means.resize(m, d);
  g.variances.resize(m, d);
  for (Eigen::Index j = 0; j < m; ++j) {
    g.weights(j) = w[static_cast<std::size_t>(j)];
    for (Eigen::Index k = 0; k < d; ++k) {
      g.means(j, k) = mu[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
      g.variances(j, k) = var[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
    }
  }
  return g;
}

// n frames drawn from g.
FeatureMatrix sample(const DiagonalGmm& g, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::discrete_distribution<int> pick(g.weights.data(), g.weights.data() + g.weights.size());
  std::normal_distribution<float> z(0.0F, 1.0F);
  FeatureMatrix x(n, g.dims());
  for (int t = 0; t < n; ++t) {
    const int j = pick(rng);
    for (int k = 0; k < g.dims(); ++k)
      x(t, k) = g.means(j, k) + std::sqrt(g.variances(j, k)) * z(rng);
  }
  return x;
}

double log_normal(double x, double mu, double var) {
  return -0.5 * (std::log(2.0 * std::numbers::pi * var) + (x - mu) * (x - mu) / var);
}

TEST(Gmm, DensityIsTheDiagonalGaussianFormula) {
  const auto g = make_gmm({0.3F, 0.7F}, {{1, 2}, {-1, 0}}, {{0.5F, 2}, {1, 0.25F}});
  FeatureMatrix x(2, 2);
  x << 0, 0, 0.5F, -1;
  const GmmEvaluator e(g);
  const Eigen::MatrixXf ld = e.component_log_densities(x);
  const Eigen::VectorXf ll = e.frame_log_likelihoods(x);
  for (int t = 0; t < 2; ++t) {
    const double a = std::log(0.3) + log_normal(x(t, 0), 1, 0.5) + log_normal(x(t, 1), 2, 2);
    const double b = std::log(0.7) + log_normal(x(t, 0), -1, 1) + log_normal(x(t, 1), 0, 0.25);
    EXPECT_NEAR(ld(t, 0), a, 1e-4);
    EXPECT_NEAR(ld(t, 1), b, 1e-4);
    EXPECT_NEAR(ll(t), std::log(std::exp(a) + std::exp(b)), 1e-4);  // Eq. (7), one frame
  }
  EXPECT_NEAR(e.log_likelihood(x), ll(0) + ll(1), 1e-4);  // Eq. (7): product over frames
}

TEST(Gmm, ValidateRefusesImpossibleModels) {
  auto g = make_gmm({0.5F, 0.5F}, {{0}, {1}}, {{1}, {1}});
  EXPECT_NO_THROW(g.validate());
  auto w = g;
  w.weights(0) = 0.9F;
  EXPECT_THROW(w.validate(), std::invalid_argument);
  auto v = g;
  v.variances(1, 0) = 0.0F;
  EXPECT_THROW(v.validate(), std::invalid_argument);
  auto s = g;
  s.means.resize(3, 1);
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

const DiagonalGmm& truth3() {
  static const auto g = make_gmm({0.5F, 0.3F, 0.2F}, {{0, 0}, {4, 1}, {-3, 4}},
                                 {{1, 0.5F}, {0.25F, 1}, {0.5F, 0.5F}});
  return g;
}

// Matches each true component to the trained one with the nearest mean.
int nearest(const DiagonalGmm& g, const Eigen::RowVectorXf& mu) {
  int best = 0;
  for (int j = 1; j < g.components(); ++j)
    if ((g.means.row(j) - mu).norm() < (g.means.row(best) - mu).norm()) best = j;
  return best;
}

TEST(Em, RecoversAKnownMixture) {
  const auto x = sample(truth3(), 6000, 1);
  EmConfig c;
  c.components = 3;
  c.iterations = 100;
  EmReport r;
  const auto g = train_gmm(x, c, &r);
  for (int j = 0; j < 3; ++j) {
    const int k = nearest(g, truth3().means.row(j));
    // Sampling error of 6000 frames: weights ~0.007, means ~0.02, variances ~4 % (1 sd);
    // the bounds are about 4 sd.
    EXPECT_NEAR(g.weights(k), truth3().weights(j), 0.03) << "component " << j;
    EXPECT_LT((g.means.row(k) - truth3().means.row(j)).cwiseAbs().maxCoeff(), 0.1) << j;
    for (int d = 0; d < 2; ++d)
      EXPECT_NEAR(g.variances(k, d) / truth3().variances(j, d), 1.0, 0.15) << j << "," << d;
  }
  // EM never lowers the likelihood once the mixture has its size (after the last split).
  ASSERT_GT(r.log_likelihoods.size(), 3U);
  for (std::size_t i = r.log_likelihoods.size() - 3; i + 1 < r.log_likelihoods.size(); ++i)
    EXPECT_GE(r.log_likelihoods[i + 1], r.log_likelihoods[i] - 1e-5);
}

TEST(Em, RefusesTooFewFrames) {
  const auto x = sample(truth3(), 50, 2);
  EmConfig c;
  c.components = 8;
  try {
    (void)train_gmm(x, c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("too few"));
  }
}

// Our EM and OpenCV's on the same data: held-out log-likelihoods within sampling noise.
TEST(Em, AgreesWithOpenCvEm) {
  const auto g4 =
      make_gmm({0.25F, 0.25F, 0.25F, 0.25F}, {{0, 0, 0}, {2, 2, 0}, {-2, 1, 1}, {0, -2, 2}},
               {{1, 1, 1}, {0.5F, 1, 0.5F}, {1, 0.3F, 1}, {0.5F, 0.5F, 2}});
  const auto train = sample(g4, 8000, 3);
  const auto test = sample(g4, 4000, 4);
  EmConfig c;
  c.components = 4;
  c.iterations = 200;
  const auto ours = train_gmm(train, c);
  auto cv_em = cv::ml::EM::create();
  cv_em->setClustersNumber(4);
  cv_em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_DIAGONAL);
  cv_em->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-8));
  cv::Mat samples(static_cast<int>(train.rows()), 3, CV_64F);
  for (int t = 0; t < train.rows(); ++t)
    for (int k = 0; k < 3; ++k) samples.at<double>(t, k) = train(t, k);
  ASSERT_TRUE(cv_em->trainEM(samples));
  double cv_ll = 0.0;
  for (int t = 0; t < test.rows(); ++t) {
    cv::Mat s(1, 3, CV_64F);
    for (int k = 0; k < 3; ++k) s.at<double>(0, k) = test(t, k);
    cv_ll += cv_em->predict2(s, cv::noArray())[0];
  }
  cv_ll /= static_cast<double>(test.rows());
  const double our_ll = GmmEvaluator(ours).log_likelihood(test) / static_cast<double>(test.rows());
  const double truth_ll = GmmEvaluator(g4).log_likelihood(test) / static_cast<double>(test.rows());
  // Both fit the truth to within sampling noise (~0.02 nats per frame for 8000 frames), so they
  // agree with each other and are close to the true model.
  EXPECT_NEAR(our_ll, cv_ll, 0.02);
  EXPECT_NEAR(our_ll, truth_ll, 0.03);
}

// Reynolds 2000 Eqs. (11)-(14) with one component: mu' = n/(n+r) xbar + r/(n+r) mu.
TEST(Map, OneComponentIsTheWeightedMeanOfDataAndPrior) {
  const auto ubm = make_gmm({1.0F}, {{0.0F, 1.0F}}, {{1.0F, 1.0F}});
  FeatureMatrix x(8, 2);
  for (int t = 0; t < 8; ++t) {
    x(t, 0) = 2.0F + (t % 2 == 0 ? 0.5F : -0.5F);  // mean 2
    x(t, 1) = 3.0F;
  }
  MapConfig c;
  c.relevance_factor = 16.0;
  const auto mu = map_adapt_means(ubm, x, c);
  // n = 8: alpha = 8 / 24 = 1/3.
  EXPECT_NEAR(mu(0, 0), 2.0 / 3.0, 1e-5);
  EXPECT_NEAR(mu(0, 1), 1.0 + (3.0 - 1.0) / 3.0, 1e-5);
  c.relevance_factor = 0.0;  // no prior: the data's mean
  const auto ml = map_adapt_means(ubm, x, c);
  EXPECT_NEAR(ml(0, 0), 2.0, 1e-5);
  EXPECT_NEAR(ml(0, 1), 3.0, 1e-5);
}

TEST(Map, ComponentsWithoutDataKeepTheBackgroundMeans) {
  const auto ubm = make_gmm({0.5F, 0.5F}, {{-10.0F}, {10.0F}}, {{1.0F}, {1.0F}});
  FeatureMatrix x(100, 1);
  for (int t = 0; t < 100; ++t) x(t, 0) = 11.0F + 0.01F * static_cast<float>(t % 7);
  const auto mu = map_adapt_means(ubm, x, MapConfig{});
  EXPECT_NEAR(mu(0, 0), -10.0F, 1e-4);  // P(component 0 | x ~ 11) ~ e^-200: no data
  // Component 1: n = 100, alpha = 100/116.
  const double xbar = x.col(0).cast<double>().mean();
  EXPECT_NEAR(mu(1, 0), 100.0 / 116.0 * xbar + 16.0 / 116.0 * 10.0, 1e-4);
}

// With well separated components the frame's few best background components carry all of each
// adapted model's likelihood, so top-C scoring is exact to rounding; top_c = M is exact anyway.
// (On speech, tests/speaker/pipeline compares the decisions of top-5 and exact scoring.)
TEST(Scorer, FastScoringAgreesWithExactWhenComponentsAreApart) {
  std::vector<float> w(8, 0.125F);
  std::vector<std::vector<float>> mu, var;
  for (int j = 0; j < 8; ++j) {
    std::vector<float> m(6, 0.0F);
    for (int d = 0; d < 6; ++d)
      m[static_cast<std::size_t>(d)] =
          8.0F * static_cast<float>((j >> (d % 3)) & 1) + (d >= 3 ? 4.0F * j : 0.0F);
    mu.push_back(m);
    var.push_back(std::vector<float>(6, 1.0F));
  }
  const auto truth = make_gmm(w, mu, var);
  EmConfig c;
  c.components = 8;
  const auto ubm = train_gmm(sample(truth, 8000, 5), c);
  FeatureMatrix a = sample(truth, 2000, 6), b = sample(truth, 2000, 7);
  a.col(0).array() += 0.5F;
  b.col(1).array() -= 0.5F;
  const std::vector<Eigen::MatrixXf> spk = {map_adapt_means(ubm, a, MapConfig{}),
                                            map_adapt_means(ubm, b, MapConfig{}), ubm.means};
  const SpeakerScorer exact(ubm, spk, 0), fast(ubm, spk, 2), all(ubm, spk, 8);
  EXPECT_EQ(exact.top_c(), 0);
  EXPECT_EQ(all.top_c(), 0);  // top_c >= M is exact scoring
  FeatureMatrix test = sample(truth, 500, 8);
  test.col(0).array() += 0.5F;
  const Eigen::VectorXd le = exact.llr_sums(test), lf = fast.llr_sums(test);
  // A model equal to the background scores 0 in exact scoring and <= 0 with top-C (the
  // components left out can only lower it).
  EXPECT_NEAR(le(2), 0.0, 1e-2);
  EXPECT_LE(lf(2), 1e-3);
  // Neighbouring components are >= 8 standard deviations apart: what top-2 leaves out is
  // below e^-8 of a frame's likelihood; float rounding over 500 frames dominates.
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(lf(s), le(s), 0.05) << s;
  EXPECT_GT(le(0), 50.0);  // the data's own speaker wins clearly
  EXPECT_GT(le(0), le(1));
  // Per frame, the LLRs agree too.
  EXPECT_LT((exact.frame_llrs(test) - fast.frame_llrs(test)).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace sigtrack::speaker

// The paper's equations (paper 1 §4.1, paper 2 §3.1) on hand-made inputs, with values computed
// by hand (written out next to each expectation).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <vector>

#include "sigtrack/audition/interaural_model.hpp"
#include "sigtrack/audition/localizer.hpp"

namespace sigtrack::audition {
namespace {

// A head model whose IPD is 0.01 rad per degree at every frequency: easy to compute by hand.
class LinearStub final : public InterauralModel {
 public:
  double ipd_rad(double azimuth_deg, double) const override { return 0.01 * azimuth_deg; }
  double iid_db(double, double) const override { return 0.0; }
  std::string describe() const override { return "stub"; }
};

// A model that predicts the same IPD everywhere.
class ConstantStub final : public InterauralModel {
 public:
  explicit ConstantStub(double ipd) : ipd_(ipd) {}
  double ipd_rad(double, double) const override { return ipd_; }
  double iid_db(double, double) const override { return 0.0; }
  std::string describe() const override { return "constant"; }

 private:
  double ipd_;
};

InterauralBin bin(double f_hz, double phase_rad, double magnitude = 1.0, double pl = 1.0,
                  double pr = 1.0) {
  return {f_hz, std::polar(magnitude, phase_rad), pl, pr, 1};
}

// Phi(x) by the complementary error function (independent of Boost's normal distribution).
double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Distances are ~1e-4: a relative tolerance of 1e-12 is rounding only.
constexpr double kRel = 1e-12;

TEST(Eq1IpdDistance, AveragesSquaredWrappedDifferenceOverFrequency) {
  const LinearStub model;
  const std::vector<double> az = {0.0, 10.0, 20.0};
  // Harmonics at 200 Hz (phase 0.2) and 400 Hz (phase -0.1); 2 kHz is above the 1.5 kHz limit.
  const std::vector<InterauralBin> bins = {bin(200, 0.2), bin(400, -0.1), bin(2000, 3.0)};
  int used = 0;
  const auto d = ipd_distances(bins, model, az, 1500.0, IpdWeighting::kEqual, &used);
  EXPECT_EQ(used, 2);
  // d(0)  = [(0 - 0.2)^2 / 200 + (0 + 0.1)^2 / 400] / 2 = [2e-4 + 2.5e-5] / 2 = 1.125e-4
  // d(10) = [(0.1 - 0.2)^2 / 200 + (0.1 + 0.1)^2 / 400] / 2 = [5e-5 + 1e-4] / 2 = 7.5e-5
  // d(20) = [0 + (0.2 + 0.1)^2 / 400] / 2 = 1.125e-4
  EXPECT_NEAR(d[0], 1.125e-4, 1.125e-4 * kRel);
  EXPECT_NEAR(d[1], 7.5e-5, 7.5e-5 * kRel);
  EXPECT_NEAR(d[2], 1.125e-4, 1.125e-4 * kRel);
}

TEST(Eq1IpdDistance, LimitIsExclusiveAndSelectable) {
  const LinearStub model;
  const std::vector<double> az = {0.0};
  const std::vector<InterauralBin> bins = {bin(600, 0.3), bin(1200, 0.3), bin(1400, 0.3)};
  int used = 0;
  ipd_distances(bins, model, az, 1200.0, IpdWeighting::kEqual, &used);  // paper 1: < 1200 Hz
  EXPECT_EQ(used, 1);
  ipd_distances(bins, model, az, 1500.0, IpdWeighting::kEqual, &used);  // paper 2: < 1.5 kHz
  EXPECT_EQ(used, 3);
}

TEST(Eq1IpdDistance, PhaseDifferenceIsWrapped) {
  // Predicted 3.0 rad, measured -3.0 rad: the nearest branch is 6 - 2 pi = -0.2832 rad, not 6.
  const ConstantStub model(3.0);
  const std::vector<double> az = {0.0};
  const auto d =
      ipd_distances(std::vector{bin(100, -3.0)}, model, az, 1500.0, IpdWeighting::kEqual);
  const double e = 6.0 - 2.0 * std::numbers::pi;
  EXPECT_NEAR(d[0], e * e / 100.0, 1e-15);
}

TEST(Eq1IpdDistance, CrossMagnitudeWeighting) {
  const LinearStub model;
  const std::vector<double> az = {0.0};
  const std::vector<InterauralBin> bins = {bin(200, 0.2, 2.0), bin(400, -0.1, 1.0)};
  const auto d = ipd_distances(bins, model, az, 1500.0, IpdWeighting::kCrossMagnitude);
  // [2 * 0.04 / 200 + 1 * 0.01 / 400] / (2 + 1) = (4e-4 + 2.5e-5) / 3
  EXPECT_NEAR(d[0], 4.25e-4 / 3.0, 1e-4 * kRel);
}

TEST(Eq1IpdDistance, NoBinsGivesZeroDistances) {
  const LinearStub model;
  const std::vector<double> az = {0.0, 5.0};
  int used = -1;
  const auto d = ipd_distances(std::vector{bin(2000, 1.0), bin(300, 0.0, 0.0)}, model, az, 1500.0,
                               IpdWeighting::kEqual, &used);
  EXPECT_EQ(used, 0);  // one above the limit, one with a zero cross-spectrum (no phase)
  EXPECT_EQ(d, (std::vector<double>{0.0, 0.0}));
}

TEST(Eq2IpdBelief, OneMinusPhiOfStandardisedDistance) {
  // d = {1, 2, 3}: m = 2, s = (1 + 0 + 1) / 3 = 2/3, n = 3, sqrt(s/n) = sqrt(2)/3;
  // z = (d - m) / sqrt(s/n) = {-3/sqrt(2), 0, 3/sqrt(2)} = {-2.1213, 0, 2.1213}.
  const std::vector<double> d = {1.0, 2.0, 3.0};
  const IpdBelief b = ipd_belief(d, IpdBeliefSpread::kStandardError);
  const double z = 3.0 / std::sqrt(2.0);
  // The smallest distance gets the highest belief: 1 - Phi(-2.1213) = Phi(2.1213) = 0.98305.
  EXPECT_NEAR(b.belief[0], phi(z), 1e-12);
  EXPECT_NEAR(b.belief[0], 0.98305, 1e-5);  // table value of Phi(2.1213)
  EXPECT_NEAR(b.belief[1], 0.5, 1e-12);
  EXPECT_NEAR(b.belief[2], 1.0 - phi(z), 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(b.belief[i] + b.doubt[i], 1.0, 1e-15);
}

TEST(Eq2IpdBelief, StandardDeviationVariant) {
  // Ours: z = (d - m) / sqrt(s) = {-1.2247, 0, 1.2247}; Phi(1.2247) = 0.88966.
  const std::vector<double> d = {1.0, 2.0, 3.0};
  const IpdBelief b = ipd_belief(d, IpdBeliefSpread::kStandardDeviation);
  EXPECT_NEAR(b.belief[0], 0.88966, 1e-5);
  EXPECT_NEAR(b.belief[2], 1.0 - 0.88966, 1e-5);
}

TEST(Eq2IpdBelief, SaturatesButDoubtKeepsTheOrder) {
  // 37 hypotheses, d = |i - 18|: m = 342/37, s = 4218/37 - m^2 = 28.56, sqrt(s/37) = 0.879;
  // z(d=0) = -10.5 and z(d=1) = -9.4: both beliefs round to exactly 1 in double precision.
  std::vector<double> d;
  for (int i = 0; i < 37; ++i) d.push_back(std::abs(i - 18));
  const IpdBelief b = ipd_belief(d, IpdBeliefSpread::kStandardError);
  EXPECT_EQ(b.belief[18], 1.0);
  EXPECT_EQ(b.belief[17], 1.0);
  EXPECT_GT(b.doubt[18], 0.0);
  EXPECT_LT(b.doubt[18], b.doubt[17]);  // still ordered by distance
  EXPECT_NEAR(b.doubt[18],
              phi(-(342.0 / 37.0) / std::sqrt((4218.0 / 37.0 - std::pow(342.0 / 37.0, 2)) / 37.0)),
              1e-30);
}

TEST(Eq2IpdBelief, NoVariationMeansNoKnowledge) {
  const IpdBelief b =
      ipd_belief(std::vector<double>{0.0, 0.0, 0.0}, IpdBeliefSpread::kStandardError);
  EXPECT_EQ(b.belief, (std::vector<double>{0.5, 0.5, 0.5}));
}

TEST(Table1IidBelief, SumOverBandInDb) {
  // 1 kHz and 3.1 kHz are outside 1.5-3 kHz; inside: +10 dB, -20 dB, +3.0103 dB.
  const std::vector<InterauralBin> bins = {bin(1000, 0, 1, 10, 1), bin(1500, 0, 1, 10, 1),
                                           bin(2000, 0, 1, 1, 100), bin(3000, 0, 1, 2, 1),
                                           bin(3100, 0, 1, 5, 1)};
  int used = 0;
  const double i = iid_sum_db(bins, 1500.0, 3000.0, &used);
  EXPECT_EQ(used, 3);
  EXPECT_NEAR(i, 10.0 - 20.0 + 10.0 * std::log10(2.0), 1e-12);
}

TEST(Table1IidBelief, LouderEarsSideGetsTheHigherBelief) {
  const IidBeliefConfig cfg;  // 0.65 / 0.5 / 0.35, centre +-30 deg
  const std::vector<double> az = {-90, -35, -30, 0, 30, 35, 90};
  // I > 0: the left ear is louder (DESIGN.md): positive azimuths (left) get 0.65.
  EXPECT_EQ(iid_belief(az, 3.0, true, cfg),
            (std::vector<double>{0.35, 0.35, 0.5, 0.5, 0.5, 0.65, 0.65}));
  EXPECT_EQ(iid_belief(az, -3.0, true, cfg),
            (std::vector<double>{0.65, 0.65, 0.5, 0.5, 0.5, 0.35, 0.35}));
  // "If the value of I is non-negative, the direction is decided as left."
  EXPECT_EQ(iid_belief(az, 0.0, true, cfg), iid_belief(az, 3.0, true, cfg));
  // No IID bins at all: no side (ours).
  EXPECT_EQ(iid_belief(az, 0.0, false, cfg), std::vector<double>(7, 0.5));
}

TEST(Table1IidBelief, NumbersComeFromConfig) {
  IidBeliefConfig cfg;
  cfg.centre_half_width_deg = 10;
  cfg.belief_centre = 0.4;
  cfg.belief_louder_side = 0.9;
  cfg.belief_quieter_side = 0.1;
  EXPECT_EQ(iid_belief(std::vector<double>{-15, -10, 10, 15}, 1.0, true, cfg),
            (std::vector<double>{0.1, 0.4, 0.4, 0.9}));
}

TEST(Eq3DempsterShafer, CombinesTwoBeliefVectors) {
  // 0.9*0.35 + 0.1*0.35 + 0.9*0.65 = 0.315 + 0.035 + 0.585 = 0.935
  // 0.5*0.5 + 0.5*0.5 + 0.5*0.5 = 0.75
  // 0.1*0.65 + 0.9*0.65 + 0.1*0.35 = 0.065 + 0.585 + 0.035 = 0.685
  const double ipd[] = {0.9, 0.5, 0.1};
  const double iid[] = {0.35, 0.5, 0.65};
  const double expected[] = {0.935, 0.75, 0.685};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dempster_shafer(ipd[i], iid[i]), expected[i], 1e-15);
  EXPECT_EQ(dempster_shafer(1.0, 0.35), 1.0);  // a certain IPD cannot be lowered by IID
  EXPECT_EQ(dempster_shafer(0.0, 0.0), 0.0);
}

LocalizationConfig three_hypotheses() {
  LocalizationConfig cfg;
  cfg.azimuth = {-10.0, 10.0, 10.0};
  return cfg;
}

TEST(PaperLocalizer, HandComputedScoresOnThreeHypotheses) {
  const PaperLocalizer loc(three_hypotheses(), std::make_shared<LinearStub>());
  // Both harmonics have phase 0.1 rad, as predicted at +10 deg; a 2 kHz bin, left ear 6 dB louder.
  const std::vector<InterauralBin> bins = {bin(200, 0.1), bin(400, 0.1),
                                           bin(2000, 0.0, 1.0, 4.0, 1.0)};
  const PaperScores s = loc.score(bins);
  // d(-10) = [0.2^2/200 + 0.2^2/400]/2 = 1.5e-4; d(0) = [0.1^2/200 + 0.1^2/400]/2 = 3.75e-5;
  // d(10) = 0.
  ASSERT_EQ(s.distance.size(), 3U);
  EXPECT_NEAR(s.distance[0], 1.5e-4, 1e-16);
  EXPECT_NEAR(s.distance[1], 3.75e-5, 1e-16);
  EXPECT_NEAR(s.distance[2], 0.0, 1e-16);
  // m = 6.25e-5; s = (8.75e-5^2 + 2.5e-5^2 + 6.25e-5^2) / 3 = 4.0625e-9; sqrt(s/3) = 3.6799e-5;
  // z = {2.3778, -0.67937, -1.6984}.
  const double sd = std::sqrt(4.0625e-9 / 3.0);
  const double z[] = {8.75e-5 / sd, -2.5e-5 / sd, -6.25e-5 / sd};
  EXPECT_NEAR(z[0], 2.3778, 1e-4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.bf_ipd[i], 1.0 - phi(z[i]), 1e-9) << i;
    // All three lie in the +-30 deg centre band: BF_IID = 0.5 whatever the level.
    EXPECT_EQ(s.bf_iid[i], 0.5);
    EXPECT_NEAR(s.combined[i], 1.0 - phi(z[i]) * 0.5, 1e-9) << i;
  }
  EXPECT_EQ(s.ipd_bins, 2);
  EXPECT_EQ(s.iid_bins, 1);
  EXPECT_NEAR(s.iid_sum_db, 10.0 * std::log10(4.0), 1e-12);
  const LocalizationResult r = loc.localize(bins);
  ASSERT_EQ(r.n_best.size(), 3U);
  EXPECT_EQ(r.n_best[0].azimuth_deg, 10.0);
  EXPECT_EQ(r.n_best[1].azimuth_deg, 0.0);
  EXPECT_EQ(r.n_best[2].azimuth_deg, -10.0);
  EXPECT_NEAR(r.n_best[0].belief, 1.0 - phi(z[2]) * 0.5, 1e-9);
}

TEST(PaperLocalizer, IidBreaksAnIpdTieBetweenSides) {
  // A model symmetric in azimuth gives +-40 deg the same distance; the IID (left louder)
  // decides for +40 through Eq. (3).
  class Symmetric final : public InterauralModel {
   public:
    double ipd_rad(double az, double) const override { return 0.01 * std::abs(az); }
    double iid_db(double, double) const override { return 0.0; }
    std::string describe() const override { return "symmetric"; }
  };
  LocalizationConfig cfg;
  cfg.azimuth = {-40.0, 40.0, 10.0};
  cfg.ipd_belief_spread = IpdBeliefSpread::kStandardDeviation;  // no saturation
  const PaperLocalizer loc(cfg, std::make_shared<Symmetric>());
  const auto r = loc.localize(std::vector{bin(300, 0.4), bin(2000, 0.0, 1.0, 2.0, 1.0)});
  EXPECT_EQ(r.n_best[0].azimuth_deg, 40.0);
  EXPECT_EQ(r.n_best[1].azimuth_deg, -40.0);
  // Flip the level: the right side wins.
  const auto l = loc.localize(std::vector{bin(300, 0.4), bin(2000, 0.0, 1.0, 1.0, 2.0)});
  EXPECT_EQ(l.n_best[0].azimuth_deg, -40.0);
}

TEST(PaperLocalizer, NBestLengthFromConfig) {
  LocalizationConfig cfg;  // 37 hypotheses
  cfg.n_best_directions = 20;
  const PaperLocalizer loc(cfg, std::make_shared<LinearStub>());
  EXPECT_EQ(loc.localize(std::vector{bin(300, 0.2)}).n_best.size(), 20U);
  cfg.n_best_directions = 50;
  EXPECT_EQ(PaperLocalizer(cfg, std::make_shared<LinearStub>())
                .localize(std::vector{bin(300, 0.2)})
                .n_best.size(),
            37U);
}

TEST(GccPhat, HandComputedSteeredResponse) {
  const GccPhatLocalizer loc(three_hypotheses(), std::make_shared<LinearStub>());
  // Two bins with phase 0.1 (magnitudes do not matter after the phase transform); 50 Hz and
  // 5 kHz lie outside the 90 Hz - 3 kHz band.
  const std::vector<InterauralBin> bins = {bin(200, 0.1, 7.0), bin(400, 0.1, 0.01), bin(50, 2.0),
                                           bin(5000, -2.0)};
  int used = 0;
  const auto s = loc.steered_response(bins, &used);
  EXPECT_EQ(used, 2);
  // score(theta) = mean of cos(0.1 - 0.01 theta): cos(0.2), cos(0.1), cos(0).
  EXPECT_NEAR(s[0], std::cos(0.2), 1e-15);
  EXPECT_NEAR(s[1], std::cos(0.1), 1e-15);
  EXPECT_NEAR(s[2], 1.0, 1e-15);
  const auto r = loc.localize(bins);
  EXPECT_EQ(r.n_best[0].azimuth_deg, 10.0);
  EXPECT_NEAR(r.n_best[0].belief, 1.0, 1e-15);
  EXPECT_EQ(r.n_best[2].azimuth_deg, -10.0);
}

TEST(GccPhat, FixedBinTableGivesTheSameResponse) {
  // The table (cos and sin of the model's phase, made once) against the per-bin trigonometry, on
  // the rigid sphere at an STFT's bins, every hypothesis; a bin without cross-spectrum and the
  // bins outside the band are absent in both.
  LocalizationConfig cfg;
  cfg.head.kind = HeadModelKind::kSphere;
  const GccPhatLocalizer loc(cfg, make_interaural_model(cfg));
  std::vector<double> hz;
  std::vector<InterauralBin> bins;
  for (int k = 1; k < 300; ++k) {
    hz.push_back(k * 11.71875);
    const double phase = std::fmod(0.37 * k, 2.0 * std::numbers::pi) - std::numbers::pi;
    bins.push_back(bin(hz.back(), phase, k % 7 == 0 ? 0.0 : 0.5 + 0.01 * k));
  }
  const auto table = loc.fixed_bins(hz);
  const auto expected = loc.steered_response(bins);
  const auto got = loc.steered_response(table, bins);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-12) << i;
  bins.pop_back();
  EXPECT_THROW(loc.steered_response(table, bins), std::invalid_argument);
}

// The harmonic steered response (method harmonic_srp), phase only, on hand-made harmonics.
LocalizationConfig srp_phase_only(SrpWeighting weighting) {
  LocalizationConfig cfg = three_hypotheses();
  cfg.method = LocalizationMethod::kHarmonicSrp;
  cfg.harmonic_srp.weighting = weighting;
  cfg.harmonic_srp.interaural_level = false;
  return cfg;
}

TEST(HarmonicSrp, InterauralCoherenceOfASum) {
  // Two frames of equal power, phases 0 and pi/2: |1 + j| / sqrt(2 * 2) = sqrt(2) / 2.
  EXPECT_NEAR(interaural_coherence(bin(200, std::numbers::pi / 4, std::sqrt(2.0), 2.0, 2.0)),
              std::sqrt(2.0) / 2.0, 1e-15);
  EXPECT_EQ(interaural_coherence(bin(200, 0.0, 1.0, 1.0, 1.0)), 1.0);
  EXPECT_EQ(interaural_coherence(bin(200, 0.0, 1.0, 0.0, 1.0)), 0.0);  // no power: no evidence
}

TEST(HarmonicSrp, EqualWeightsIsThePhaseTransform) {
  const HarmonicSrpLocalizer loc(srp_phase_only(SrpWeighting::kEqual),
                                 std::make_shared<LinearStub>());
  // As GccPhat.HandComputedSteeredResponse: two harmonics of phase 0.1 inside 90 Hz - 3 kHz, two
  // outside (50 Hz, 5 kHz); the magnitudes do not matter.
  const std::vector<InterauralBin> bins = {
      bin(200, 0.1, 7.0, 49.0, 1.0), bin(400, 0.1, 0.01, 1e-4, 1.0), bin(50, 2.0), bin(5000, -2.0)};
  int used = 0;
  const auto s = loc.steered_response(bins, &used);
  EXPECT_EQ(used, 2);
  EXPECT_NEAR(s[0], std::cos(0.2), 1e-15);
  EXPECT_NEAR(s[1], std::cos(0.1), 1e-15);
  EXPECT_NEAR(s[2], 1.0, 1e-15);
}

TEST(HarmonicSrp, MixedWithAnotherResponseByWeight) {
  // harmonic_srp.full_band_weight: (own + w x other) / (1 + w). Equal weights, harmonics of
  // phases 0.1 and -0.1 (-10, 0, +10 deg): own = ((1 + cos 0.2) / 2, cos 0.1, (1 + cos 0.2) / 2),
  // 0 deg best alone. Another response (1, 0, 0) with w = 1 puts -10 deg first at
  // ((1 + cos 0.2) / 2 + 1) / 2, then 0 deg at cos(0.1) / 2 = 0.4975 above +10 deg at
  // (1 + cos 0.2) / 4 = 0.4950.
  const HarmonicSrpLocalizer loc(srp_phase_only(SrpWeighting::kEqual),
                                 std::make_shared<LinearStub>());
  const std::vector<InterauralBin> bins = {bin(300, 0.1), bin(600, -0.1)};
  const std::vector<double> other = {1.0, 0.0, 0.0};
  EXPECT_EQ(loc.localize(bins).n_best[0].azimuth_deg, 0.0);
  const LocalizationResult mixed = loc.localize_mixed(bins, other, 1.0);
  ASSERT_EQ(mixed.n_best.size(), 3U);
  EXPECT_EQ(mixed.n_best[0].azimuth_deg, -10.0);
  EXPECT_NEAR(mixed.n_best[0].belief, ((1.0 + std::cos(0.2)) / 2.0 + 1.0) / 2.0, 1e-15);
  EXPECT_EQ(mixed.n_best[1].azimuth_deg, 0.0);
  EXPECT_NEAR(mixed.n_best[1].belief, std::cos(0.1) / 2.0, 1e-15);
  EXPECT_EQ(mixed.n_best[2].azimuth_deg, 10.0);
  EXPECT_NEAR(mixed.n_best[2].belief, (1.0 + std::cos(0.2)) / 4.0, 1e-15);
  // Weight 0, or a response over other azimuths: the group's own response alone.
  EXPECT_EQ(loc.localize_mixed(bins, other, 0.0).n_best[0].azimuth_deg, 0.0);
  EXPECT_EQ(loc.localize_mixed(bins, std::vector<double>{1.0, 0.0}, 1.0).n_best[0].azimuth_deg,
            0.0);
}

TEST(HarmonicSrp, CoherenceWeightingTrustsTheSteadyHarmonic) {
  // A steady harmonic (coherence 1) at +10 deg's phase 0.1 and a smeared one (coherence 0.2:
  // |C| = 0.2 with P_L = P_R = 1) at -10 deg's phase -0.1. Weights 1^2 = 1 and 0.2^2 = 0.04:
  // score(theta) = (cos(0.1 - 0.01 theta) + 0.04 cos(-0.1 - 0.01 theta)) / 1.04.
  const HarmonicSrpLocalizer loc(srp_phase_only(SrpWeighting::kCoherence),
                                 std::make_shared<LinearStub>());
  const std::vector<InterauralBin> bins = {bin(300, 0.1), bin(600, -0.1, 0.2)};
  const auto s = loc.steered_response(bins);
  EXPECT_NEAR(s[2], (1.0 + 0.04 * std::cos(0.2)) / 1.04, 1e-15);
  EXPECT_NEAR(s[0], (std::cos(0.2) + 0.04) / 1.04, 1e-15);
  EXPECT_EQ(loc.localize(bins).n_best[0].azimuth_deg, 10.0);
  // With equal weights 0 deg is best: cos(0.1) on both harmonics, above (1 + cos(0.2)) / 2.
  const HarmonicSrpLocalizer equal(srp_phase_only(SrpWeighting::kEqual),
                                   std::make_shared<LinearStub>());
  EXPECT_EQ(equal.localize(bins).n_best[0].azimuth_deg, 0.0);
}

TEST(HarmonicSrp, InterauralLevelTellsTheSides) {
  // A model whose phase cannot tell +-40 deg apart (|theta|) but whose level can: +6 dB on the
  // left for theta > 0. A harmonic with the left ear 4 x (6.02 dB) louder and phase 0.4 matches
  // +40 deg exactly: a = (2^(1/2) e^(j0.2), 2^(-1/2) e^(-j0.2)) is R's eigenvector, score 1.
  class Lateral final : public InterauralModel {
   public:
    double ipd_rad(double az, double) const override { return 0.01 * std::abs(az); }
    double iid_db(double az, double) const override {
      return az > 0 ? 20.0 * std::log10(2.0) : az < 0 ? -20.0 * std::log10(2.0) : 0.0;
    }
    std::string describe() const override { return "lateral"; }
  };
  LocalizationConfig cfg;
  cfg.azimuth = {-40.0, 40.0, 80.0};
  cfg.method = LocalizationMethod::kHarmonicSrp;
  const HarmonicSrpLocalizer loc(cfg, std::make_shared<Lateral>());
  // R = [4 2e^(j0.4); 2e^(-j0.4) 1]: rank one, coherence 1.
  const std::vector<InterauralBin> bins = {bin(1000, 0.4, 2.0, 4.0, 1.0)};
  const auto s = loc.steered_response(bins);
  EXPECT_NEAR(s[1], 1.0, 1e-12);
  // -40 deg: rho = 1/2: a^H R a / (|a|^2 tr R) = (4/2 + 2 + 2 * 2) / (2.5 * 5) = 0.64 -> 0.28.
  EXPECT_NEAR(s[0], 2.0 * 0.64 - 1.0, 1e-12);
  const auto r = loc.localize(bins);
  ASSERT_EQ(r.n_best.size(), 2U);
  EXPECT_EQ(r.n_best[0].azimuth_deg, 40.0);
  // Beliefs for association: in [0, 1], best first.
  EXPECT_NEAR(r.n_best[0].belief, 1.0, 1e-12);
  EXPECT_NEAR(r.n_best[1].belief, 0.28, 1e-12);
}

TEST(HarmonicSrp, BeliefsAreClampedToTheUnitInterval) {
  // Phase 3 rad, far from every hypothesis: scores cos(3 - 0.01 theta) near -1, beliefs 0, still
  // 3 ranked candidates.
  const HarmonicSrpLocalizer loc(srp_phase_only(SrpWeighting::kEqual),
                                 std::make_shared<LinearStub>());
  const auto r = loc.localize(std::vector{bin(300, 3.0)});
  ASSERT_EQ(r.n_best.size(), 3U);
  for (const auto& d : r.n_best) {
    EXPECT_GE(d.belief, 0.0);
    EXPECT_LE(d.belief, 1.0);
  }
  EXPECT_EQ(r.n_best[0].azimuth_deg, 10.0);  // cos(2.9) is the largest of the three
  EXPECT_EQ(make_localizer(srp_phase_only(SrpWeighting::kEqual), std::make_shared<LinearStub>())
                ->localize(std::vector{bin(300, 0.1)})
                .n_best[0]
                .azimuth_deg,
            10.0);
}

TEST(Accumulate, CrossSpectraAndPowersAdd) {
  InterauralBin sum;
  accumulate(sum, {100.0, {1.0, 0.0}, 1.0, 1.0, 1});
  accumulate(sum, {102.0, {0.0, 3.0}, 3.0, 3.0, 1});
  EXPECT_EQ(sum.cross, std::complex<double>(1.0, 3.0));
  EXPECT_EQ(sum.power_left, 4.0);
  EXPECT_EQ(sum.power_right, 4.0);
  EXPECT_EQ(sum.frames, 2);
  // Power-weighted frequency: (100 * 2 + 102 * 6) / 8 = 101.5.
  EXPECT_NEAR(sum.frequency_hz, 101.5, 1e-12);
  // The phase of the sum is energy-weighted: atan(3), not the mean of 0 and pi/2.
  EXPECT_NEAR(std::arg(sum.cross), std::atan(3.0), 1e-15);
}

TEST(Accumulate, HarmonicsOfAnF0TrackByNumber) {
  const std::vector<HarmonicEvidence> frames = {
      {100.0, {{100.0, {1, 0}, 1, 1, 1}, {200.0, {1, 0}, 1, 1, 1}}},
      {101.0, {{101.0, {1, 0}, 1, 1, 1}, {202.0, {0, 1}, 1, 1, 1}, {303.0, {1, 1}, 1, 1, 1}}}};
  const HarmonicEvidence sum = accumulate_harmonics(frames);
  EXPECT_NEAR(sum.f0_hz, 100.5, 1e-12);
  ASSERT_EQ(sum.harmonics.size(), 3U);
  EXPECT_NEAR(sum.harmonics[0].frequency_hz, 100.5, 1e-12);
  EXPECT_EQ(sum.harmonics[0].frames, 2);
  EXPECT_EQ(sum.harmonics[1].cross, std::complex<double>(1.0, 1.0));
  EXPECT_EQ(sum.harmonics[2].frames, 1);
}

}  // namespace
}  // namespace sigtrack::audition

// Direction clusters: the directions a frame's peaks come from, and each peak's, on hand-made
// peaks from a free-field pair (phase only, so that every number below follows from the
// geometry): two talkers are two directions with each peak labelled right, one talker is one
// direction and no labels, and the first time constant after a start or a turn splits nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sigtrack/audition/direction_clusters.hpp"
#include "sigtrack/audition/interaural_model.hpp"

namespace sigtrack::audition {
namespace {

constexpr double kHopS = 0.03;
// 10 cm apart: the phase is unambiguous up to c / (2 d) = 1715 Hz, above every voting peak.
const auto kModel = std::make_shared<FreeFieldModel>(0.10, 343.0);

// One peak of a plane wave from `azimuth_deg` at `hz`: X_L conj(X_R) with the model's IPD.
InterauralBin peak_from(double azimuth_deg, double hz) {
  const double ipd = kModel->ipd_rad(azimuth_deg, hz);
  return {hz, std::polar(1.0, ipd), 1.0, 1.0, 1};
}

// Harmonics 1-8 of a 200 Hz voice from a_deg and of a 230 Hz voice from b_deg.
std::vector<InterauralBin> two_voices(double a_deg, double b_deg) {
  std::vector<InterauralBin> peaks;
  for (int n = 1; n <= 8; ++n) {
    peaks.push_back(peak_from(a_deg, 200.0 * n));
    peaks.push_back(peak_from(b_deg, 230.0 * n));
  }
  return peaks;
}

DirectionClusters clusters(DirectionClustersConfig config = {}) {
  return DirectionClusters(config, kModel, AzimuthGridConfig{}.azimuths_deg(), kHopS);
}

TEST(DirectionClusters, TwoTalkersAreTwoDirectionsAndEachPeakIsTheirs) {
  auto c = clusters();
  std::vector<int> of_peak;
  const auto peaks = two_voices(-40.0, 30.0);
  for (int frame = 0; frame < 20; ++frame) c.update(peaks, of_peak);
  ASSERT_EQ(c.directions_deg().size(), 2U);
  // Within one 5 deg step of the grid: a low partial's thin votes spread over a wide arc, wider
  // to the side, where sin(theta) and so the phase change least (-40 came out at -45).
  std::vector<double> found = c.directions_deg();
  std::sort(found.begin(), found.end());
  EXPECT_NEAR(found[0], -40.0, 5.0);
  EXPECT_NEAR(found[1], 30.0, 5.0);
  const auto nearer = [&](double azimuth_deg) {
    return std::abs(azimuth_deg - found[0]) < std::abs(azimuth_deg - found[1]) ? found[0]
                                                                               : found[1];
  };
  ASSERT_EQ(of_peak.size(), peaks.size());
  int right = 0;
  int wrong = 0;
  for (std::size_t p = 0; p < peaks.size(); ++p) {
    if (of_peak[p] < 0) continue;  // undecided: allowed, a low partial hardly tells
    const double expected = nearer(p % 2 == 0 ? -40.0 : 30.0);  // peaks alternate A, B
    (c.directions_deg()[static_cast<std::size_t>(of_peak[p])] == expected ? right : wrong) += 1;
  }
  EXPECT_EQ(wrong, 0);
  // 70 deg apart, a partial above ~300 Hz is told by far more than the margin.
  EXPECT_GE(right, 12);
}

TEST(DirectionClusters, OneTalkerIsOneDirectionAndNoPeakIsLabelled) {
  auto c = clusters();
  std::vector<int> of_peak;
  std::vector<InterauralBin> peaks;
  for (int n = 1; n <= 12; ++n) peaks.push_back(peak_from(25.0, 180.0 * n));
  for (int frame = 0; frame < 20; ++frame) c.update(peaks, of_peak);
  ASSERT_EQ(c.directions_deg().size(), 1U);
  EXPECT_DOUBLE_EQ(c.directions_deg().front(), 25.0);
  for (const int d : of_peak) EXPECT_EQ(d, -1);
}

TEST(DirectionClusters, NothingIsSplitWithinOneTimeConstantOfAStartOrAReset) {
  DirectionClustersConfig config;
  config.time_constant_ms = 240.0;  // 8 frames of 30 ms
  auto c = clusters(config);
  std::vector<int> of_peak;
  const auto peaks = two_voices(-40.0, 30.0);
  const auto labelled = [&] {
    return std::count_if(of_peak.begin(), of_peak.end(), [](int d) { return d >= 0; });
  };
  // Meanwhile at most one direction is reported: nothing downstream splits by directions
  // whose peaks are all unlabelled.
  for (int frame = 1; frame < 8; ++frame) {
    c.update(peaks, of_peak);
    EXPECT_EQ(labelled(), 0) << "frame " << frame;
    EXPECT_LE(c.directions_deg().size(), 1U) << "frame " << frame;
  }
  c.update(peaks, of_peak);  // the 8th
  EXPECT_GT(labelled(), 0);
  EXPECT_EQ(c.directions_deg().size(), 2U);
  c.reset();  // the body turned
  EXPECT_TRUE(c.directions_deg().empty());
  c.update(peaks, of_peak);
  EXPECT_EQ(labelled(), 0);
  EXPECT_LE(c.directions_deg().size(), 1U);
}

TEST(DirectionClusters, OnlyPeaksThatOneDirectionExplainsVote) {
  // A bin whose phase no direction gives (beyond the largest IPD of this pair at 500 Hz) votes
  // for none: alone, such bins make no direction at all.
  auto c = clusters();
  std::vector<int> of_peak;
  const double max_ipd = kModel->ipd_rad(90.0, 500.0);
  const std::vector<InterauralBin> impossible{{500.0, std::polar(1.0, 2.0 * max_ipd), 1.0, 1.0, 1}};
  for (int frame = 0; frame < 20; ++frame) c.update(impossible, of_peak);
  EXPECT_TRUE(c.directions_deg().empty());
}

TEST(DirectionClusters, BadSetupIsRefused) {
  const auto grid = AzimuthGridConfig{}.azimuths_deg();
  EXPECT_THROW(DirectionClusters({}, nullptr, grid, kHopS), std::invalid_argument);
  EXPECT_THROW(DirectionClusters({}, kModel, {}, kHopS), std::invalid_argument);
  EXPECT_THROW(DirectionClusters({}, kModel, grid, 0.0), std::invalid_argument);
  DirectionClustersConfig none;
  none.max_directions = 0;
  EXPECT_THROW(DirectionClusters(none, kModel, grid, kHopS), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::audition

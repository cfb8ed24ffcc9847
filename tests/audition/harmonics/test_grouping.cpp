// Harmonic grouping on hand-made peak lists: one complex, two at once, the nearest-integer rule,
// sub- and super-octave candidates, each peak in one group.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "sigtrack/audition/harmonics.hpp"

namespace sigtrack::audition {
namespace {

SpectralPeak peak_at(double hz, double power = 1.0) {
  SpectralPeak p;
  p.frequency_hz = hz;
  p.bin = static_cast<int>(std::lround(hz / (48000.0 / 4096.0)));
  p.power = power;
  p.floor_power = power / 100.0;  // 20 dB SNR
  p.snr_db = 20.0;
  p.rise_db = 20.0;
  p.left = {1.0, 0.0};
  p.right = {1.0, 0.0};
  return p;
}

std::vector<SpectralPeak> sorted(std::vector<SpectralPeak> peaks) {
  std::sort(peaks.begin(), peaks.end(), [](const SpectralPeak& a, const SpectralPeak& b) {
    return a.frequency_hz < b.frequency_hz;
  });
  return peaks;
}

std::vector<SpectralPeak> harmonics_of(double f0, int from, int to, double max_hz = 3000.0) {
  std::vector<SpectralPeak> peaks;
  for (int n = from; n <= to && n * f0 <= max_hz; ++n) peaks.push_back(peak_at(n * f0));
  return peaks;
}

TEST(NearestHarmonic, MeasuresTheDistanceToTheNearestInteger) {
  EXPECT_EQ(nearest_harmonic(2.95).number, 3);
  EXPECT_NEAR(nearest_harmonic(2.95).distance, 0.05, 1e-12);
  EXPECT_EQ(nearest_harmonic(3.04).number, 3);
  EXPECT_NEAR(nearest_harmonic(3.04).distance, 0.04, 1e-12);
  EXPECT_NEAR(nearest_harmonic(3.5).distance, 0.5, 1e-12);
}

TEST(Grouping, TenHarmonicsOf150HzAreOneGroup) {
  const auto peaks = harmonics_of(150.0, 1, 10);
  const auto groups = group_harmonics(peaks, GroupingConfig{});
  ASSERT_EQ(groups.size(), 1U);
  // Exact harmonics: the least-squares F0 is exact (up to rounding).
  EXPECT_NEAR(groups[0].f0_hz, 150.0, 1e-9);
  ASSERT_EQ(groups[0].harmonics.size(), 10U);
  for (int n = 1; n <= 10; ++n) {
    EXPECT_EQ(groups[0].harmonics[static_cast<std::size_t>(n - 1)].harmonic_number, n);
  }
  // Power and SNR sums: 10 peaks of power 1 over floors of 0.01 each: 20 dB.
  EXPECT_NEAR(groups[0].power, 10.0, 1e-12);
  EXPECT_NEAR(groups[0].snr_db, 20.0, 1e-9);
}

TEST(Grouping, AnOvertoneJustBelowAMultipleIsGroupedByTheNearestIntegerRule) {
  // F0 200 Hz with its third harmonic at 2.95 F0 = 590 Hz. The paper's printed rule,
  // |F_n/F0 - floor(F_n/F0)| = |2.95 - 2| = 0.95 > 0.06, would reject it; the nearest-integer
  // distance |2.95 - 3| = 0.05 <= 0.06 accepts it.
  std::vector<SpectralPeak> peaks{peak_at(200.0), peak_at(400.0), peak_at(590.0), peak_at(800.0),
                                  peak_at(1000.0)};
  const double ratio = 590.0 / 200.0;
  ASSERT_GT(std::abs(ratio - std::floor(ratio)), 0.06);  // what floor() would do
  const auto groups = group_harmonics(peaks, GroupingConfig{});
  ASSERT_EQ(groups.size(), 1U);
  ASSERT_EQ(groups[0].harmonics.size(), 5U);
  EXPECT_EQ(groups[0].harmonics[2].harmonic_number, 3);
  EXPECT_DOUBLE_EQ(groups[0].harmonics[2].peak.frequency_hz, 590.0);
  // Least squares: F0 = sum n f_n / sum n^2 = (200 + 800 + 1770 + 3200 + 5000) / 55 = 199.45;
  // then 590 / 199.45 = 2.958 stays within the tolerance of 3.
  EXPECT_NEAR(groups[0].f0_hz, 10970.0 / 55.0, 1e-9);
}

TEST(Grouping, TwoTalkersAtOnceGiveTwoGroupsWithTheirF0s) {
  // 120 Hz and 210 Hz, harmonics up to 3 kHz. They share 840, 1680 and 2520 Hz (7 x 120 =
  // 4 x 210): each of those peaks goes to one group only.
  std::vector<SpectralPeak> peaks = harmonics_of(120.0, 1, 25);
  for (const SpectralPeak& p : harmonics_of(210.0, 1, 14)) {
    const bool shared = std::any_of(peaks.begin(), peaks.end(), [&](const SpectralPeak& q) {
      return std::abs(q.frequency_hz - p.frequency_hz) < 1e-9;
    });
    if (!shared) peaks.push_back(p);
  }
  peaks = sorted(peaks);
  const auto groups = group_harmonics(peaks, GroupingConfig{});
  ASSERT_EQ(groups.size(), 2U);
  std::vector<double> f0s{groups[0].f0_hz, groups[1].f0_hz};
  std::sort(f0s.begin(), f0s.end());
  EXPECT_NEAR(f0s[0], 120.0, 1.2);  // within 1 %
  EXPECT_NEAR(f0s[1], 210.0, 2.1);
  // Every peak in at most one group, and every peak is in one of them.
  std::multiset<double> used;
  for (const auto& g : groups) {
    for (const auto& h : g.harmonics) used.insert(h.peak.frequency_hz);
  }
  EXPECT_EQ(used.size(), peaks.size());
  for (const double f : used) EXPECT_EQ(used.count(f), 1U) << f;
}

TEST(Grouping, AManAndAWomanAtOnceGiveTwoGroupsThoughTheirCombsCross) {
  // A man at 110 Hz (27 harmonics to 2970 Hz) and a woman at 197 Hz (15 harmonics to 2955 Hz)
  // at once. Three of the woman's harmonics lie within one 11.7 Hz bin of one of the man's and
  // make one peak with it, placed at the man's: 985 with 990, 1970 with 1980 and 2758 with
  // 2750 Hz (9, 18 and 25 x 110).
  std::vector<SpectralPeak> peaks = harmonics_of(110.0, 1, 27);
  for (int n = 1; n <= 15; ++n) {
    if (n == 5 || n == 10 || n == 14) continue;  // 985, 1970, 2758 Hz: inside 990, 1980, 2750
    peaks.push_back(peak_at(n * 197.0));
  }
  peaks = sorted(peaks);
  // The paper's rule as shipped (masked slots count as missing), and with masked slots.
  GroupingConfig masked;
  masked.masked_slots_not_missing = true;
  for (const GroupingConfig& config : {GroupingConfig{}, masked}) {
    SCOPED_TRACE(config.masked_slots_not_missing ? "masked slots" : "default");
    const auto groups = group_harmonics(peaks, config);
    ASSERT_EQ(groups.size(), 2U);
    // The fuller comb first: 110 Hz with all 27 harmonics (no 197-Hz harmonic is within its
    // 0.06 x 110 = 6.6 Hz: the nearest, 1773 against 1760 Hz, is 13 Hz off).
    EXPECT_NEAR(groups[0].f0_hz, 110.0, 1e-9);  // exact harmonics: exact least squares
    EXPECT_EQ(groups[0].harmonics.size(), 27U);
    EXPECT_NEAR(groups[1].f0_hz, 197.0, 1e-9);
    EXPECT_EQ(groups[1].harmonics.size(), 12U);
    // Slots 5, 10 and 14 of 197 Hz hold the first group's 990, 1980 and 2750 Hz (5.03, 10.05
    // and 13.96 x 197: within 0.06). Counted missing: 12 - 0.5 x 3 = 10.5; masked by the other
    // voice: 12 - 0 = 12.
    EXPECT_NEAR(groups[1].score, config.masked_slots_not_missing ? 12.0 : 10.5, 1e-12);
  }
}

TEST(Grouping, TheSubOctaveOfAComplexDoesNotWin) {
  // Harmonics of 200 Hz: 100 Hz explains them too (as its even harmonics) but misses every odd
  // slot: score 14 - 0.5 * 14 = 7 < 14.
  const auto groups = group_harmonics(harmonics_of(200.0, 1, 14), GroupingConfig{});
  ASSERT_EQ(groups.size(), 1U);
  EXPECT_NEAR(groups[0].f0_hz, 200.0, 1e-9);
}

TEST(Grouping, AMissingFundamentalIsFoundFromItsOvertones) {
  // 2..8 x 100 Hz, no 100 Hz peak: the candidate 200/2 = 100 collects 7 peaks, missing one slot
  // (100 Hz is in the band): 7 - 0.5 = 6.5, above 200 Hz's 4 (200, 400, 600, 800).
  const auto groups = group_harmonics(harmonics_of(100.0, 2, 8), GroupingConfig{});
  ASSERT_GE(groups.size(), 1U);
  EXPECT_NEAR(groups[0].f0_hz, 100.0, 1e-9);
  EXPECT_EQ(groups[0].harmonics.size(), 7U);
}

TEST(Grouping, FewerPeaksThanTheMinimumMakeNoGroup) {
  GroupingConfig config;
  config.min_harmonics = 3;
  EXPECT_TRUE(group_harmonics(harmonics_of(150.0, 1, 2), config).empty());
  EXPECT_EQ(group_harmonics(harmonics_of(150.0, 1, 3), config).size(), 1U);
}

TEST(Grouping, MistunedPeaksBeyondTheToleranceAreLeftOut) {
  // 150 Hz harmonics 1..6 plus a peak at 4.5 x 150 = 675 Hz (0.5 from any multiple): not grouped.
  std::vector<SpectralPeak> peaks = harmonics_of(150.0, 1, 6);
  peaks.push_back(peak_at(675.0));
  peaks = sorted(peaks);
  const auto groups = group_harmonics(peaks, GroupingConfig{});
  ASSERT_EQ(groups.size(), 1U);
  EXPECT_EQ(groups[0].harmonics.size(), 6U);
  for (const auto& h : groups[0].harmonics) EXPECT_NE(h.peak.frequency_hz, 675.0);
}

TEST(Grouping, ASparseFitOfLeftoverPeaksIsNoGroup) {
  // Harmonics {3, 5, 8, 9} of 300 Hz: 4 peaks, but slots 1, 2, 4, 6, 7 (all in the band) are
  // empty: score 4 - 0.5 * 5 = 1.5 < min_score 2. (Nor can another F0 in 80-400 Hz explain
  // three of them: 900, 1500, 2400, 2700 Hz have no common divisor there but 300 and 100.)
  const std::vector<SpectralPeak> peaks{peak_at(900.0), peak_at(1500.0), peak_at(2400.0),
                                        peak_at(2700.0)};
  EXPECT_TRUE(group_harmonics(peaks, GroupingConfig{}).empty());
  // With min_score 0 and no limit on the lowest harmonic, the paper's rule alone would group
  // them.
  GroupingConfig lax;
  lax.min_score = -100.0;
  lax.max_lowest_harmonic = 40;
  EXPECT_EQ(group_harmonics(peaks, lax).size(), 1U);
}

TEST(Grouping, ASecondCombWithinFifteenPercentOfTheFirstIsDropped) {
  // 200 Hz (10 harmonics) and a weaker comb 6 % higher, 212 Hz (10 harmonics of half the power;
  // what a glide within the window leaves): the two score the same, 10, and the stronger wins.
  // 212 is 1.06 x 200, just within the tolerance, but 200 itself is nearer to slot 1, and no
  // other 212-Hz harmonic fits 200 Hz. The 212-Hz comb is found second, within
  // min_f0_separation = 15 % of the first: dropped. Without the rule it would be a second group.
  std::vector<SpectralPeak> peaks = harmonics_of(200.0, 1, 10);
  for (int n = 1; n <= 10; ++n) peaks.push_back(peak_at(n * 212.0, 0.5));
  peaks = sorted(peaks);
  const auto groups = group_harmonics(peaks, GroupingConfig{});
  ASSERT_EQ(groups.size(), 1U);
  EXPECT_NEAR(groups[0].f0_hz, 200.0, 2.0);
  GroupingConfig no_rule;
  no_rule.min_f0_separation = 0.0;
  EXPECT_EQ(group_harmonics(peaks, no_rule).size(), 2U);

  // Two voices 30 % apart (200 and 260 Hz, none of 260's harmonics within 12 Hz of a multiple
  // of 200) stay two.
  std::vector<SpectralPeak> two = harmonics_of(200.0, 1, 10);
  for (const SpectralPeak& p : harmonics_of(260.0, 1, 8)) two.push_back(p);
  EXPECT_EQ(group_harmonics(sorted(two), GroupingConfig{}).size(), 2U);
}

TEST(Grouping, APriorF0WinsATie) {
  // Harmonics 2, 4, 6, 8 of 100 Hz = 1..4 of 200 Hz, plus 300 and 500 Hz (3 and 5 x 100): the
  // comb of 100 Hz finds 6 peaks and misses slots 1 and 7: 6 - 1 = 5; that of 200 Hz finds 4
  // and misses none: 4. A live track at 200 Hz adds its bonus (1): 5 against 5, and the
  // stronger comb (100 Hz, 6 peaks) still wins the tie on power; with the bonus at 2, 200 Hz
  // wins.
  std::vector<SpectralPeak> peaks{peak_at(200.0), peak_at(300.0), peak_at(400.0),
                                  peak_at(500.0), peak_at(600.0), peak_at(800.0)};
  const std::vector<double> prior{200.0};
  EXPECT_NEAR(group_harmonics(peaks, GroupingConfig{}, prior)[0].f0_hz, 100.0, 1.0);
  GroupingConfig strong;
  strong.prior_bonus = 2.0;
  EXPECT_NEAR(group_harmonics(peaks, strong, prior)[0].f0_hz, 200.0, 1.0);
}

}  // namespace
}  // namespace sigtrack::audition

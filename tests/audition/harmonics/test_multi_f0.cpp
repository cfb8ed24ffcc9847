// The multi-F0 estimator (Klapuri 2006) on hand-made spectra: one voice's F0 (not its octave
// or sub-octave), two voices at once, none in silence; and the grouper taking its F0s first.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "sigtrack/audition/f0_tracks.hpp"
#include "sigtrack/audition/harmonics.hpp"
#include "sigtrack/audition/multi_f0.hpp"

namespace sigtrack::audition {
namespace {

constexpr double kFs = 48000.0;
constexpr double kBinHz = kFs / 4096.0;
constexpr int kFirstBin = 7;  // ~82 Hz
constexpr int kBins = 252;    // to ~3030 Hz

// A Hann window's amplitude response at `delta` bins from a partial (1 at 0, 0.5 at +-1).
double hann_response(double delta) {
  const double d = std::abs(delta);
  if (d < 1e-9) return 1.0;
  if (std::abs(d - 1.0) < 1e-9) return 0.5;
  if (d >= 2.0) return 0.0;
  const double x = std::numbers::pi * d;
  return std::sin(x) / x / (1.0 - d * d);
}

struct Spectrum {
  std::vector<float> power = std::vector<float>(kBins, 0.0F);
  // Harmonics from..to of f0 with amplitude 1 / n (a voice's falling spectrum), times `gain`.
  void add_voice(double f0, int from, int to, double gain = 1.0) {
    for (int n = from; n <= to && n * f0 < 3000.0; ++n) add_partial(n * f0, gain / n);
  }
  void add_partial(double hz, double amplitude) {
    const double centre = hz / kBinHz - kFirstBin;
    for (int k = static_cast<int>(std::floor(centre)) - 1; k <= static_cast<int>(centre) + 2; ++k) {
      if (k < 0 || k >= kBins) continue;
      const double a = amplitude * hann_response(k - centre);
      power[static_cast<std::size_t>(k)] += static_cast<float>(a * a);
    }
  }
  BandSpectrum view() const { return {power, kFirstBin, kBinHz, kFs}; }
};

MultiF0Estimator estimator() { return MultiF0Estimator(80.0, 400.0, 3000.0, SalienceConfig{}); }

bool found_near(const std::vector<F0Estimate>& found, double f0, double tolerance = 0.01) {
  return std::any_of(found.begin(), found.end(),
                     [&](const F0Estimate& e) { return std::abs(e.f0_hz / f0 - 1.0) < tolerance; });
}

TEST(MultiF0, OneVoiceGivesItsF0FirstNotAnOctaveAway) {
  for (const double f0 : {110.0, 183.0, 265.0}) {
    Spectrum s;
    s.add_voice(f0, 1, 20);
    auto e = estimator();
    const auto found = e.estimate(s.view(), 4, 0.15);
    ASSERT_FALSE(found.empty()) << f0;
    // 1 %: the tau grid (0.5 samples) is 0.2 % apart at 265 Hz.
    EXPECT_NEAR(found.front().f0_hz / f0, 1.0, 0.01) << f0;
  }
}

TEST(MultiF0, TwoVoicesTalkingTogetherAreTheFirstTwoFound) {
  // F0s 1.57 apart (no simple ratio), the second 3 dB weaker, among chance peaks as a room
  // leaves them (one every ~60 Hz, at a tenth of the voices' low partials).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> where(100.0, 2900.0);
  for (const auto& [a, b] : {std::pair{150.0, 236.0}, std::pair{205.0, 128.0}}) {
    Spectrum s;
    s.add_voice(a, 1, 18);
    s.add_voice(b, 1, 12, std::pow(10.0, -3.0 / 20.0));
    for (int i = 0; i < 45; ++i) s.add_partial(where(rng), 0.1);
    auto e = estimator();
    const auto found = e.estimate(s.view(), 4, 0.15);
    ASSERT_GE(found.size(), 2U) << a << " + " << b;
    const std::vector<F0Estimate> first_two(found.begin(), found.begin() + 2);
    EXPECT_TRUE(found_near(first_two, a)) << a << " + " << b;
    EXPECT_TRUE(found_near(first_two, b)) << a << " + " << b;
  }
}

TEST(MultiF0, BoundedSweepsFindWhatThePlainSearchFinds) {
  // After the first F0 the estimator skips taus whose first salience cannot win, and sums the
  // first sweep four taus at a time; the F0s and their saliences must be the plain search's
  // exactly (same floats), on spectra of one to three voices among chance peaks.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> f0_of(85.0, 390.0);
  std::uniform_real_distribution<double> where(90.0, 2990.0);
  std::uniform_real_distribution<double> gain_db(-12.0, 0.0);
  int second_f0s = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Spectrum s;
    const int voices = 1 + trial % 3;
    for (int v = 0; v < voices; ++v)
      s.add_voice(f0_of(rng), 1, 20, std::pow(10.0, gain_db(rng) / 20.0));
    for (int i = 0; i < 30; ++i) s.add_partial(where(rng), 0.05 + 0.1 * (i % 3));
    for (const double separation : {0.0, 0.15}) {
      auto bounded = estimator();
      auto plain = estimator();
      plain.set_exhaustive_sweeps(true);
      const auto a = bounded.estimate(s.view(), 4, separation);
      const auto b = plain.estimate(s.view(), 4, separation);
      ASSERT_EQ(a.size(), b.size()) << trial;
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].f0_hz, b[i].f0_hz) << trial << " #" << i;
        EXPECT_EQ(a[i].salience, b[i].salience) << trial << " #" << i;
      }
      second_f0s += a.size() >= 2 ? 1 : 0;
    }
  }
  EXPECT_GT(second_f0s, 60);  // most trials reach the bounded sweeps at all
}

TEST(MultiF0, SilenceGivesNoF0) {
  Spectrum s;  // all zero above the floor
  auto e = estimator();
  EXPECT_TRUE(e.estimate(s.view(), 4, 0.15).empty());
  EXPECT_TRUE(e.estimate({}, 4, 0.15).empty());
}

TEST(MultiF0, BadSettingsAreRefused) {
  EXPECT_THROW(MultiF0Estimator(400.0, 80.0, 3000.0, SalienceConfig{}), std::invalid_argument);
  SalienceConfig c;
  c.cancellation = 1.5;
  EXPECT_THROW(MultiF0Estimator(80.0, 400.0, 3000.0, c), std::invalid_argument);
}

SpectralPeak peak_at(double hz, double power) {
  SpectralPeak p;
  p.frequency_hz = hz;
  p.bin = static_cast<int>(std::lround(hz / kBinHz));
  p.power = power;
  p.floor_power = power / 100.0;
  p.snr_db = 20.0;
  p.rise_db = 20.0;
  return p;
}

TEST(SalienceGrouping, TheEstimatesGoFirstThenThePeakSearchOnWhatTheyLeft) {
  // A louder 310 Hz voice with 9 harmonics and a 200 Hz one with 6: the peak search alone
  // takes 310 Hz first; with the estimator's [200 Hz] the 200 Hz group comes first and the
  // 310 Hz one is still found, by the peak search on the peaks left.
  std::vector<SpectralPeak> peaks;
  for (int n = 1; n <= 9; ++n) peaks.push_back(peak_at(310.0 * n, 4.0));
  for (int n = 1; n <= 6; ++n) peaks.push_back(peak_at(200.0 * n, 1.0));
  std::sort(peaks.begin(), peaks.end(), [](const SpectralPeak& x, const SpectralPeak& y) {
    return x.frequency_hz < y.frequency_hz;
  });
  GroupingConfig peaks_only;
  const auto by_peaks = group_harmonics(peaks, peaks_only);
  ASSERT_GE(by_peaks.size(), 1U);
  EXPECT_NEAR(by_peaks.front().f0_hz, 310.0, 1.0);

  GroupingConfig salience = peaks_only;
  salience.f0_candidates = F0Candidates::kSalience;
  const std::vector<F0Estimate> estimates{{201.0, 1.0}};  // refined onto the peaks: 200 Hz
  const auto groups = group_harmonics(peaks, salience, {}, estimates);
  ASSERT_EQ(groups.size(), 2U);
  EXPECT_NEAR(groups[0].f0_hz, 200.0, 0.5);
  EXPECT_GE(groups[0].harmonics.size(), 6U);  // and 2790 Hz, 310 x 9 = 200 x 13.95
  EXPECT_NEAR(groups[1].f0_hz, 310.0, 0.5);
  EXPECT_GE(groups[1].harmonics.size(), 8U);
  // An estimate the peaks do not bear out (no comb at 97 Hz's multiples) makes no group.
  const std::vector<F0Estimate> unfounded{{97.0, 1.0}};
  const auto only_search = group_harmonics(peaks, salience, {}, unfounded);
  ASSERT_FALSE(only_search.empty());
  EXPECT_NEAR(only_search.front().f0_hz, 310.0, 1.0);
}

TEST(SalienceGrouping, OneVoiceMakesOneGroupAtItsF0) {
  // The estimator may offer the voice's octave second (only a part of each partial is
  // cancelled, Klapuri 2006 §2.3), but its peaks are the first group's by then: one group.
  for (const double f0 : {130.0, 190.0, 240.0}) {
    Spectrum s;
    s.add_voice(f0, 1, 15);
    std::vector<SpectralPeak> peaks;
    for (int n = 1; n <= 15 && n * f0 < 3000.0; ++n)
      peaks.push_back(peak_at(n * f0, 1.0 / (n * n)));
    GroupingConfig config;
    config.f0_candidates = F0Candidates::kSalience;
    auto e = estimator();
    const auto estimates = e.estimate(s.view(), config.max_groups, config.min_f0_separation);
    const auto groups = group_harmonics(peaks, config, {}, estimates);
    ASSERT_EQ(groups.size(), 1U) << f0;
    EXPECT_NEAR(groups.front().f0_hz, f0, 0.01 * f0);
  }
}

// Two talkers' voices 7.5 % apart in F0 (200 and 215 Hz), each with harmonics 1-8, peaks in
// ascending order with each peak's direction (0 or 1, PeakSources::of_peak).
struct TwoDirections {
  std::vector<SpectralPeak> peaks;
  std::vector<int> source;
  Spectrum spectrum;
  TwoDirections() {
    std::vector<std::pair<SpectralPeak, int>> both;
    for (int n = 1; n <= 8; ++n) {
      both.emplace_back(peak_at(200.0 * n, 1.0 / n), 0);
      both.emplace_back(peak_at(215.0 * n, 1.0 / n), 1);
    }
    std::sort(both.begin(), both.end(), [](const auto& x, const auto& y) {
      return x.first.frequency_hz < y.first.frequency_hz;
    });
    for (const auto& [p, s] : both) {
      peaks.push_back(p);
      source.push_back(s);
    }
    spectrum.add_voice(200.0, 1, 8);
    spectrum.add_voice(215.0, 1, 8);
  }
};

TEST(SalienceGrouping, TwoDirectionsHoldTwoVoicesOfNearlyOneF0) {
  // Without directions the second F0 is within min_f0_separation (15 %) of the first: the
  // grouper takes it for the first voice's glide and drops it. With each estimate's direction,
  // each voice is a group of its own direction's peaks.
  const TwoDirections two;
  GroupingConfig config;
  config.f0_candidates = F0Candidates::kSalience;
  const std::vector<F0Estimate> estimates{{200.5, 2.0, 0}, {214.5, 1.0, 1}};
  const auto one = group_harmonics(two.peaks, config, {}, estimates);
  ASSERT_EQ(one.size(), 1U);
  EXPECT_NEAR(one.front().f0_hz, 200.0, 0.5);

  const auto groups = group_harmonics(two.peaks, config, {}, estimates, two.source);
  ASSERT_EQ(groups.size(), 2U);
  for (std::size_t g = 0; g < 2; ++g) {
    EXPECT_EQ(groups[g].source, static_cast<int>(g));
    EXPECT_NEAR(groups[g].f0_hz, g == 0 ? 200.0 : 215.0, 0.5);
    EXPECT_EQ(groups[g].harmonics.size(), 8U);
  }
  EXPECT_THROW(group_harmonics(two.peaks, config, {}, estimates, std::vector<int>{0, 1}),
               std::invalid_argument);  // one direction per peak, or none
}

TEST(SalienceGrouping, AnEstimateCollectsOnlyItsDirectionsPeaksAndTheUndecided) {
  // A 200 Hz voice heard from direction 0, and one more peak at 1800 Hz (its 9th harmonic's
  // place) heard from direction 1: the group leaves it; left undecided (-1), it is taken.
  std::vector<SpectralPeak> peaks;
  for (int n = 1; n <= 9; ++n) peaks.push_back(peak_at(200.0 * n, 1.0 / n));
  std::vector<int> source(9, 0);
  GroupingConfig config;
  config.f0_candidates = F0Candidates::kSalience;
  const std::vector<F0Estimate> estimates{{200.0, 1.0, 0}};
  source[8] = 1;
  auto groups = group_harmonics(peaks, config, {}, estimates, source);
  ASSERT_FALSE(groups.empty());
  EXPECT_EQ(groups.front().harmonics.size(), 8U);
  EXPECT_EQ(groups.front().harmonics.back().harmonic_number, 8);
  source[8] = -1;
  groups = group_harmonics(peaks, config, {}, estimates, source);
  ASSERT_FALSE(groups.empty());
  EXPECT_EQ(groups.front().harmonics.size(), 9U);
}

TEST(SalienceGrouping, TheTrackerEstimatesEachDirectionApart) {
  // The same two voices in one frame, through HarmonicTracker, with the peaks' directions:
  // the estimator runs on each direction's part of the spectrum, and both voices are groups.
  // (On the whole spectrum, measured: 215 Hz and a 400 Hz comb of 200 Hz's even harmonics.)
  const TwoDirections two;
  PeakFrame frame;
  frame.peaks = two.peaks;
  frame.above_floor_power = two.spectrum.power;
  frame.spectrum_first_bin = kFirstBin;
  frame.bin_hz = kBinHz;
  frame.sample_rate_hz = kFs;
  HarmonicsConfig config;
  config.grouping.f0_candidates = F0Candidates::kSalience;
  PeakSources sources;
  sources.of_peak = two.source;
  sources.azimuth_deg = {-40.0, 30.0};
  HarmonicTracker split(config, 0.03);
  const auto updates = split.process(frame, &sources);
  ASSERT_EQ(updates.size(), 2U);
  std::vector<std::pair<double, int>> found{{updates[0].group.f0_hz, updates[0].group.source},
                                            {updates[1].group.f0_hz, updates[1].group.source}};
  std::sort(found.begin(), found.end());
  EXPECT_NEAR(found[0].first, 200.0, 1.0);
  EXPECT_EQ(found[0].second, 0);
  EXPECT_NEAR(found[1].first, 215.0, 1.0);
  EXPECT_EQ(found[1].second, 1);
  EXPECT_NE(updates[0].track_id, updates[1].track_id);
}

}  // namespace
}  // namespace sigtrack::audition

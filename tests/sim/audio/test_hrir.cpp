// HRIR sets and the interaural delays they (and the renderer) produce.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "audio_test_util.hpp"
#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"

namespace sigtrack::sim {
namespace {

using test::band_xcorr_lag;
using test::energy;
using test::xcorr_lag;

constexpr int kFs = 48000;
constexpr int kMaxLag = 48;  // 1 ms: beyond any human or 9 cm-sphere ITD

std::unique_ptr<HrirSet> kemar() {
  // The real file from libmysofa1; a missing file fails the test (with the package's name).
  return std::make_unique<SofaHrirSet>(kKemarSofaPath, kFs);
}

TEST(SofaHrirSet, MissingFileNamesPathAndPackage) {
  const std::string path = "/nonexistent/dir/no_such_head.sofa";
  try {
    SofaHrirSet set(path);
    FAIL() << "opened a missing file";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("libmysofa-dev"), std::string::npos) << what;
  }
}

TEST(SofaHrirSet, KemarIsResampledTo48k) {
  const auto set = kemar();
  EXPECT_EQ(set->sample_rate_hz(), kFs);
  // 512 taps at 44.1 kHz last 11.6 ms: at 48 kHz that is about 557 taps.
  EXPECT_GT(set->length(), 512U);
  EXPECT_LT(set->length(), 600U);
}

// A source on one side must be louder and earlier in that side's ear (catches a flipped
// y axis between our frame and libmysofa's).
void expect_lateralised(const HrirSet& set) {
  for (double az : {90.0, -90.0}) {
    const HrirPair h = set.hrir(az, 0.0);
    const double el = energy(h.left);
    const double er = energy(h.right);
    const int lag = xcorr_lag(h.left, h.right, kMaxLag);
    if (az > 0) {
      EXPECT_GT(el, 2.0 * er) << "az " << az;  // > 3 dB louder in the left ear
      EXPECT_GT(lag, 0) << "az " << az;        // right ear lags
    } else {
      EXPECT_GT(er, 2.0 * el) << "az " << az;
      EXPECT_LT(lag, 0) << "az " << az;
    }
  }
}

TEST(SofaHrirSet, PositiveAzimuthIsLouderAndEarlierInTheLeftEar) { expect_lateralised(*kemar()); }
TEST(SphereHrirSet, PositiveAzimuthIsLouderAndEarlierInTheLeftEar) {
  expect_lateralised(SphereHrirSet{});
}

TEST(SofaHrirSet, KemarDelaysMatchTheMeasuredOnes) {
  const auto set = kemar();
  // DATA.md: about 0.25/0.52/0.73 ms at 30/60/90 deg, by broadband cross-correlation as here.
  // Tolerance 0.03 ms: the figures are rounded to 0.01 ms and an integer lag at 48 kHz is
  // quantised to 0.021 ms. A sign or axis error, or a wrong rate (44.1 vs 48 kHz is 9 %, i.e.
  // 0.066 ms at 90 deg), fails.
  const double expected_ms[] = {0.25, 0.52, 0.73};
  const double az[] = {30.0, 60.0, 90.0};
  for (int i = 0; i < 3; ++i) {
    for (double sign : {1.0, -1.0}) {
      const HrirPair h = set->hrir(sign * az[i], 0.0);
      const double itd_ms = 1000.0 * xcorr_lag(h.left, h.right, kMaxLag) / kFs;
      EXPECT_NEAR(itd_ms, sign * expected_ms[i], 0.03) << "az " << sign * az[i];
    }
  }
}

double woodworth_samples(const SphereHrirSet& set, double az_deg) {
  // Woodworth by hand: a/c (phi + sin phi), phi = azimuth in the horizontal plane.
  const auto& p = set.params();
  const double phi = az_deg * std::numbers::pi / 180.0;
  return p.head_radius_m / p.speed_of_sound_m_s * (phi + std::sin(phi)) * p.sample_rate_hz;
}

TEST(SphereHrirSet, PureDelaysAreWoodworths) {
  // alpha_min = 2 makes alpha(theta) = 2 for every angle: both ears get the same shadow filter
  // and the interaural delay is the model's pure delay alone.
  SphereHrirSet::Params params;
  params.alpha_min = 2.0;
  const SphereHrirSet set(params);
  for (double az : {30.0, 60.0, 90.0, -30.0, -60.0, -90.0}) {
    EXPECT_NEAR(set.woodworth_itd_s(az, 0.0) * kFs, woodworth_samples(set, az), 1e-9);
    const HrirPair h = set.hrir(az, 0.0);
    // 0.1 sample: the 32-tap Hann-windowed sinc is linear-phase, its delay exact; the band
    // (0.1-16 kHz) keeps away from Nyquist where its magnitude falls.
    EXPECT_NEAR(band_xcorr_lag(h.left, h.right, kFs, 100.0, 16000.0, kMaxLag),
                woodworth_samples(set, az), 0.1)
        << "az " << az;
  }
}

TEST(SphereHrirSet, BroadbandDelaysFollowWoodworth) {
  const SphereHrirSet set;
  for (double az : {30.0, 60.0, 90.0, -30.0, -60.0, -90.0}) {
    const HrirPair h = set.hrir(az, 0.0);
    // 1.5 samples: besides the pure delay, the head-shadow shelves shift the phase. From H(s):
    // the shadowed ear's shelf (alpha 0.1) has a group delay of 1.1 samples at 2 kHz and a
    // phase lag worth 1.8 samples at 4 kHz, 0.45 at 12 kHz; the lit ear's (alpha ~1.8-2) about
    // +0.5 to 0 samples. The broadband peak lands between these — the low-frequency ITD excess
    // Brown & Duda describe, not an error of the delay (PureDelaysAreWoodworths checks that).
    EXPECT_NEAR(xcorr_lag(h.left, h.right, kMaxLag), woodworth_samples(set, az), 1.5)
        << "az " << az;
  }
}

// The rendered signals' interaural delay equals the HRIR pair's own (within 1 sample).
void expect_rendered_itd_matches_hrir(const HrirSet& set) {
  const auto noise = test::white_noise(kFs / 2, 42);
  for (double az : {30.0, 60.0, 90.0, -30.0, -60.0, -90.0}) {
    const HrirPair h = set.hrir(az, 0.0);
    const int hrir_lag = xcorr_lag(h.left, h.right, kMaxLag);
    RenderOptions options;  // anechoic, no noise
    const StereoSignal out = render_binaural(
        noise,
        [az](double) {
          return SourceState{az, 0.0, 1.5};
        },
        set, options);
    const int rendered_lag = xcorr_lag(out.left, out.right, kMaxLag);
    EXPECT_NEAR(rendered_lag, hrir_lag, 1) << "az " << az;
    if (az > 0) {
      EXPECT_GT(rendered_lag, 0) << "left must lead for +azimuth, az " << az;
    } else {
      EXPECT_LT(rendered_lag, 0) << "right must lead for -azimuth, az " << az;
    }
  }
}

TEST(RenderBinaural, InterauralDelayMatchesKemarHrir) {
  expect_rendered_itd_matches_hrir(*kemar());
}
TEST(RenderBinaural, InterauralDelayMatchesSphereHrir) {
  expect_rendered_itd_matches_hrir(SphereHrirSet{});
}

}  // namespace
}  // namespace sigtrack::sim

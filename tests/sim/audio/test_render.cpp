// The renderer over time and in a room: no clicks, the room's decay, determinism, voices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "audio_test_util.hpp"
#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/hrir.hpp"
#include "sigtrack/sim/voice.hpp"

namespace sigtrack::sim {
namespace {

constexpr int kFs = 48000;

// Largest |difference of order `order`| over both ears from sample `from` on.
double max_step(const StereoSignal& s, std::size_t from, int order) {
  double m = 0.0;
  for (const auto* ch : {&s.left, &s.right}) {
    for (std::size_t i = std::max<std::size_t>(from, 2); i < ch->size(); ++i) {
      const double d1 = (*ch)[i] - (*ch)[i - 1];
      const double d2 = d1 - ((*ch)[i - 1] - (*ch)[i - 2]);
      m = std::max(m, std::abs(order == 1 ? d1 : d2));
    }
  }
  return m;
}

// A sweep from -60 to +60 deg in 2 s has no clicks: its largest sample-to-sample step is at
// most 1.25x the largest step of static renderings at every 10 deg of the sweep, for the
// signal (order 1) and for its slope (order 2).
// Why 1.25: through fixed filters a tone's step is (2 pi f / fs)^order times the output
// amplitude, and the gain between 10 deg neighbours differs by well under 2 dB (26 %). The
// linear crossfade between consecutive blocks' HRIRs keeps the effective filter continuous,
// adding only ~|y_old - y_new| / block per sample.
// The order-2 bound is the sensitive one: switching HRIRs at block boundaries without a
// crossfade steps each ear's delay by ~0.26 sample per block at 60 deg/s, a jump of
// 0.26 * 2 pi f / fs * A that is ~4x the tone's natural second difference (2 pi f / fs)^2 A
// at 500 Hz; such a renderer fails here (checked by removing the crossfade).
void expect_no_clicks(const HrirSet& set) {
  const std::size_t n = 2 * kFs;
  std::vector<float> tone(n);
  for (std::size_t i = 0; i < n; ++i) {
    tone[i] = static_cast<float>(
        0.5 * std::sin(2.0 * std::numbers::pi * 500.0 * static_cast<double>(i) / kFs));
  }
  RenderOptions options;
  const std::size_t skip = 2048;  // the onset transient of the tone itself
  std::vector<StereoSignal> statics;
  for (double az = -60.0; az <= 60.0; az += 10.0) {
    statics.push_back(render_binaural(
        tone,
        [az](double) {
          return SourceState{az, 0.0, 1.0};
        },
        set, options));
  }
  const auto moving = render_binaural(
      tone,
      [](double t) {
        return SourceState{-60.0 + 60.0 * t, 0.0, 1.0};
      },
      set, options);
  for (int order : {1, 2}) {
    double static_max = 0.0;
    for (const auto& s : statics) static_max = std::max(static_max, max_step(s, skip, order));
    const double moving_max = max_step(moving, skip, order);
    EXPECT_GT(moving_max, 0.0);
    EXPECT_LE(moving_max, 1.25 * static_max)
        << "order " << order << ": moving " << moving_max << " static " << static_max;
  }
}

TEST(RenderBinaural, MovingSourceHasNoClicksKemar) { expect_no_clicks(SofaHrirSet{}); }
TEST(RenderBinaural, MovingSourceHasNoClicksSphere) { expect_no_clicks(SphereHrirSet{}); }

TEST(RenderBinaural, DistanceAttenuatesAsOneOverR) {
  const SphereHrirSet set;
  const auto noise = test::white_noise(kFs / 4, 3);
  RenderOptions options;
  const auto near = render_binaural(
      noise,
      [](double) {
        return SourceState{20.0, 0.0, 1.0};
      },
      set, options);
  const auto far = render_binaural(
      noise,
      [](double) {
        return SourceState{20.0, 0.0, 4.0};
      },
      set, options);
  // 4x the distance: 1/16 of the energy (the 9 ms longer propagation only shifts the signal;
  // 5 % covers the edge samples that shift moves out of the fixed-length output).
  EXPECT_NEAR(test::energy(far.left) / test::energy(near.left), 1.0 / 16.0, 0.05 / 16.0);
}

TEST(ShoeboxRoom, SabineAbsorptionByHand) {
  ShoeboxRoom room;
  room.size_m = {6.0, 5.0, 3.0};
  room.rt60_s = 0.5;
  // V = 90 m^3, S = 126 m^2: alpha = 0.161 * 90 / (126 * 0.5) = 0.23.
  EXPECT_NEAR(sabine_absorption(room), 0.23, 1e-3);
}

TEST(ShoeboxRoom, FloorReflectionArrivesAtTheImageSourceDelay) {
  ShoeboxRoom room;
  room.size_m = {6.0, 5.0, 3.0};
  room.head_position_m = {2.0, 2.5, 1.2};
  room.rt60_s = 0.5;
  room.late_tail = false;
  room.max_reflection_order = 1;
  RenderOptions options;
  options.room = room;
  std::vector<float> impulse(kFs / 10, 0.0F);
  impulse[0] = 1.0F;
  // Source 2 m straight ahead at ear height: direct 2 m; floor image at 2.4 m below: sqrt(4 +
  // 2.4^2) = 3.124 m; ceiling image 3.6 m above: sqrt(4 + 3.6^2) = 4.118 m; back wall (x = 0)
  // image: 2 + 2*2 = 6 m... the first reflection is the floor's.
  const auto out = render_source(
      impulse,
      [](double) {
        return SourceState{0.0, 0.0, 2.0};
      },
      SphereHrirSet{}, options);
  std::vector<float> env(out.left.size());
  for (std::size_t i = 0; i < env.size(); ++i)
    env[i] = std::abs(out.left[i]) + std::abs(out.right[i]);
  auto peak_in = [&](double t0, double t1) {
    const auto a = static_cast<std::size_t>(t0 * kFs);
    const auto b = static_cast<std::size_t>(t1 * kFs);
    return static_cast<std::size_t>(std::max_element(env.begin() + a, env.begin() + b) -
                                    env.begin());
  };
  const double c = 343.0;
  const std::size_t direct = peak_in(0.0, 3.3 / c);
  const std::size_t floor = peak_in(2.6 / c, 3.6 / c);
  // Measured between the two peaks so the sphere's own onset delay cancels; 2 samples for
  // the fractional delays' rounding and the shadow filter's spread.
  EXPECT_NEAR(static_cast<double>(floor) - static_cast<double>(direct), (3.1241 - 2.0) / c * kFs,
              2.0);
  // The floor image is 1 reflection (pressure factor sqrt(1 - 0.23)) at 1.56x the distance;
  // it arrives from 39.8 deg below, so the ear gains differ: only a loose ratio.
  EXPECT_LT(env[floor], env[direct]);
  EXPECT_GT(env[floor], 0.2 * env[direct]);
}

ShoeboxRoom hand_room() {
  ShoeboxRoom room;
  room.size_m = {6.0, 5.0, 3.0};
  room.head_position_m = {2.0, 2.5, 1.2};
  room.rt60_s = 0.5;  // alpha = 0.23 (above), pressure reflection factor sqrt(0.77) = 0.8775
  room.max_reflection_order = 1;
  return room;
}

TEST(ShoeboxRoom, FirstOrderImagesByHand) {
  RenderOptions options;
  options.room = hand_room();
  // Source 2 m ahead of the head: room point (4, 2.5, 1.2).
  const auto paths = propagation_paths(SourceState{0.0, 0.0, 2.0}, 0.0, options);
  ASSERT_EQ(paths.size(), 7U);
  EXPECT_EQ(paths[0].reflection_order, 0);
  EXPECT_NEAR(paths[0].delay_s * 343.0, 2.0, 1e-9);
  EXPECT_NEAR(paths[0].gain, 0.5, 1e-9);
  // Mirror images in the six walls, from the head (2, 2.5, 1.2): x=0 -> (-4, 2.5, 1.2);
  // x=6 -> (8, ..); y=0 -> (4, -2.5, ..); y=5 -> (4, 7.5, ..); z=0 -> (.., -1.2); z=3 -> (.., 4.8).
  struct Expected {
    double distance, azimuth, elevation;
  };
  const Expected expected[] = {
      {6.0, 180.0, 0.0},
      {6.0, 0.0, 0.0},
      {std::sqrt(4.0 + 25.0), -std::atan2(5.0, 2.0) * 180.0 / std::numbers::pi, 0.0},
      {std::sqrt(4.0 + 25.0), std::atan2(5.0, 2.0) * 180.0 / std::numbers::pi, 0.0},
      {std::sqrt(4.0 + 2.4 * 2.4), 0.0, -std::atan2(2.4, 2.0) * 180.0 / std::numbers::pi},
      {std::sqrt(4.0 + 3.6 * 3.6), 0.0, std::atan2(3.6, 2.0) * 180.0 / std::numbers::pi},
  };
  for (const auto& e : expected) {
    bool found = false;
    for (std::size_t i = 1; i < paths.size(); ++i) {
      const auto& p = paths[i];
      if (std::abs(p.delay_s * 343.0 - e.distance) > 1e-9) continue;
      if (std::abs(std::remainder(p.azimuth_deg - e.azimuth, 360.0)) > 1e-6) continue;
      found = true;
      EXPECT_EQ(p.reflection_order, 1);
      EXPECT_NEAR(p.elevation_deg, e.elevation, 1e-6);
      EXPECT_NEAR(p.gain, std::sqrt(1.0 - 0.161 * 90.0 / (126.0 * 0.5)) / e.distance, 1e-9);
    }
    EXPECT_TRUE(found) << "image at " << e.distance << " m, az " << e.azimuth;
  }
}

TEST(ShoeboxRoom, TurningTheHeadTurnsEveryPathAndMovesNone) {
  RenderOptions options;
  ShoeboxRoom room = hand_room();
  room.max_reflection_order = 2;
  options.room = room;
  // The same source in the room (2 m along +x from the head), the head turned 0 or 70 deg left:
  // relative to the head the source is at 10 deg, then at 10 - 70 = -60 deg.
  const auto straight = propagation_paths(SourceState{10.0, 0.0, 2.0}, 0.0, options);
  const auto turned = propagation_paths(SourceState{-60.0, 0.0, 2.0}, 70.0, options);
  ASSERT_EQ(straight.size(), 25U);
  ASSERT_EQ(turned.size(), straight.size());
  for (std::size_t i = 0; i < straight.size(); ++i) {
    // Same path lengths and gains (the room didn't move)...
    EXPECT_NEAR(turned[i].delay_s, straight[i].delay_s, 1e-12) << i;
    EXPECT_NEAR(turned[i].gain, straight[i].gain, 1e-12) << i;
    EXPECT_NEAR(turned[i].elevation_deg, straight[i].elevation_deg, 1e-9) << i;
    // ...every arrival direction turned by -70 deg in the head frame.
    EXPECT_NEAR(std::remainder(turned[i].azimuth_deg - straight[i].azimuth_deg + 70.0, 360.0), 0.0,
                1e-9)
        << i;
  }
}

// Schroeder backward integration of the rendered impulse response; a line fitted to the
// decay between -10 and -40 dB (past the direct sound and early reflections).
double fitted_rt60_s(const std::vector<float>& h) {
  std::vector<double> edc(h.size() + 1, 0.0);
  for (std::size_t i = h.size(); i-- > 0;) edc[i] = edc[i + 1] + static_cast<double>(h[i]) * h[i];
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double db = 10.0 * std::log10(edc[i] / edc[0]);
    if (db > -10.0 || db < -40.0) continue;
    const double t = static_cast<double>(i) / kFs;
    sx += t, sy += db, sxx += t * t, sxy += t * db;
    ++count;
  }
  const double slope = (count * sxy - sx * sy) / (count * sxx - sx * sx);  // dB per second
  return -60.0 / slope;
}

class LateTail : public ::testing::TestWithParam<double> {};

TEST_P(LateTail, DecaysBy60DbInRt60) {
  const double rt60 = GetParam();
  ShoeboxRoom room;
  room.rt60_s = rt60;
  RenderOptions options;
  options.room = room;
  std::vector<float> impulse(static_cast<std::size_t>((rt60 * 1.5 + 0.1) * kFs), 0.0F);
  impulse[0] = 1.0F;
  const auto out = render_source(
      impulse,
      [](double) {
        return SourceState{30.0, 0.0, 2.0};
      },
      SphereHrirSet{}, options);
  // +-20 %: the brief's tolerance for a room's measured decay (noise in a single response).
  EXPECT_NEAR(fitted_rt60_s(out.left), rt60, 0.2 * rt60);
  EXPECT_NEAR(fitted_rt60_s(out.right), rt60, 0.2 * rt60);
}
INSTANTIATE_TEST_SUITE_P(Rooms, LateTail, ::testing::Values(0.3, 0.6, 1.0));

TEST(LateTail, LeftAndRightAreDecorrelated) {
  ShoeboxRoom room;
  room.rt60_s = 0.6;
  room.max_reflection_order = 0;  // the tail alone after the direct sound
  RenderOptions options;
  options.room = room;
  std::vector<float> impulse(kFs, 0.0F);
  impulse[0] = 1.0F;
  const auto out = render_source(
      impulse,
      [](double) {
        return SourceState{0.0, 0.0, 2.0};
      },
      SphereHrirSet{}, options);
  // From 50 ms on only the tail is left; independent noise: |correlation| ~ 1/sqrt(N) << 0.1.
  double lr = 0, ll = 0, rr = 0;
  for (std::size_t i = kFs / 20; i < out.left.size(); ++i) {
    lr += static_cast<double>(out.left[i]) * out.right[i];
    ll += static_cast<double>(out.left[i]) * out.left[i];
    rr += static_cast<double>(out.right[i]) * out.right[i];
  }
  ASSERT_GT(ll, 0.0);
  EXPECT_LT(std::abs(lr) / std::sqrt(ll * rr), 0.1);
}

TEST(RenderBinaural, SameSeedSameBytesOtherSeedOtherNoise) {
  const SphereHrirSet set;
  const auto voice = test::white_noise(kFs, 11);
  RenderOptions options;
  options.room = ShoeboxRoom{};
  options.background_noise_rms = 0.01;
  options.seed = 7;
  auto dir = [](double t) { return SourceState{-40.0 + 30.0 * t, 5.0, 1.5}; };
  const auto a = render_binaural(voice, dir, set, options);
  const auto b = render_binaural(voice, dir, set, options);
  ASSERT_EQ(a.left.size(), b.left.size());
  EXPECT_EQ(std::memcmp(a.left.data(), b.left.data(), a.left.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.right.data(), b.right.data(), a.right.size() * sizeof(float)), 0);
  options.seed = 8;
  const auto c = render_binaural(voice, dir, set, options);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.left.size(); ++i) differ += a.left[i] != c.left[i] ? 1 : 0;
  EXPECT_GT(differ, a.left.size() / 2);
}

TEST(RenderBinaural, BackgroundNoiseHasTheSetLevel) {
  StereoSignal s;
  s.left.assign(kFs, 0.0F);
  s.right.assign(kFs, 0.0F);
  add_background_noise(s, 0.02, 5);
  // 48000 samples: the RMS estimate's relative standard error is 1/sqrt(2N) = 0.3 %; allow 2 %.
  EXPECT_NEAR(std::sqrt(test::energy(s.left) / kFs), 0.02, 0.0004);
  EXPECT_NEAR(std::sqrt(test::energy(s.right) / kFs), 0.02, 0.0004);
}

TEST(Voice, AsteriskVoiceIsResampledTo48k) {
  const auto voice = load_voice(kAsteriskEnVoiceDir, 2.0);
  ASSERT_EQ(voice.size(), 2U * kFs);
  EXPECT_GT(std::sqrt(test::energy(voice) / voice.size()), 1e-3);  // speech, not silence
  // A resampled 8 kHz recording holds nothing above its 4 kHz Nyquist: the energy of the
  // first difference (a high-pass) stays well below that of white noise (where it is 2x).
  double diff = 0.0;
  for (std::size_t i = 1; i < voice.size(); ++i) diff += std::pow(voice[i] - voice[i - 1], 2.0);
  EXPECT_LT(diff / test::energy(voice), 1.0);
}

TEST(Voice, MissingFolderNamesThePackage) {
  try {
    (void)load_voice("/nonexistent/voice", 1.0);
    FAIL() << "loaded a missing voice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("asterisk-core-sounds-en-wav"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sigtrack::sim

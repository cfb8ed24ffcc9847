// Separation by harmonic structure: two complexes at once come out as two mono signals, each
// with its own harmonics and little of the other's.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <vector>

#include "../spectrum/test_signals.hpp"
#include "front_end.hpp"

namespace sigtrack::audition {
namespace {

constexpr int kRate = 48000;

// Amplitude of the component at frequency f in x[begin, end): |2/L sum x e^{-j w n}| (exact for a
// sinusoid on a whole number of periods, within 1/(L f) of it otherwise; here L = 1 s: < 1 %).
double amplitude_at(const std::vector<double>& x, double f, std::size_t begin, std::size_t end) {
  std::complex<double> sum{};
  const double w = 2.0 * std::numbers::pi * f / kRate;
  for (std::size_t i = begin; i < end; ++i)
    sum += x[i] * std::polar(1.0, -w * static_cast<double>(i));
  return 2.0 * std::abs(sum) / static_cast<double>(end - begin);
}

double db(double ratio) { return 20.0 * std::log10(ratio); }

TEST(Separation, ATwoTalkerMixtureComesApartByHarmonicity) {
  // Talker A: 120 Hz, 12 harmonics (to 1440 Hz), right ear 0.3 ms late. Talker B: 210 Hz,
  // 8 harmonics (to 1680 Hz), 0.2 ms early. Amplitude 0.05 each, 40 dB over the per-bin noise.
  // The multiples of 840 Hz (7 x 120 = 4 x 210, and 1680) are partials of both and go to one
  // group: they are not scored.
  const double amplitude = 0.05;
  const std::size_t onset = kRate / 2;
  test::Stereo s(5 * kRate / 2);
  test::add_white_noise(s, std::sqrt(amplitude * amplitude * 4096 / 6.0 / 1e4), 41);
  test::add_partials(s, test::harmonic_partials(120.0, 12, amplitude), 0.3e-3, kRate, onset,
                     s.size());
  test::add_partials(s, test::harmonic_partials(210.0, 8, amplitude), -0.2e-3, kRate, onset,
                     s.size());
  test::FrontEnd fe;
  fe.separate = true;
  const auto run = fe.run(s.interleaved());

  // Reassemble each track's signal and remember its F0.
  std::map<std::uint64_t, std::vector<double>> signals;
  std::map<std::uint64_t, double> f0_of;
  for (const auto& frame : run.updates) {
    for (const F0TrackUpdate& u : frame) {
      if (u.voiced) f0_of[u.track_id] = u.group.f0_hz;
    }
  }
  for (const SeparatedChunk& c : run.chunks) {
    auto& x = signals[c.track_id];
    x.resize(s.size(), 0.0);
    for (std::size_t i = 0; i < c.samples.size() && c.first_sample_index + i < x.size(); ++i) {
      x[c.first_sample_index + i] += c.samples[i];
    }
  }
  std::uint64_t track_a = 0;
  std::uint64_t track_b = 0;
  for (const auto& [id, f0] : f0_of) {
    if (std::abs(f0 - 120.0) < 2.0) track_a = id;
    if (std::abs(f0 - 210.0) < 2.0) track_b = id;
  }
  ASSERT_NE(track_a, 0U);
  ASSERT_NE(track_b, 0U);
  ASSERT_EQ(signals.count(track_a), 1U);
  ASSERT_EQ(signals.count(track_b), 1U);

  // Score the second after the onset's first 0.4 s (the tracks are voiced and steady there).
  const std::size_t begin = onset + 2 * kRate / 5;
  const std::size_t end = begin + kRate;
  const auto score = [&](std::uint64_t own_id, double own_f0, int own_count, double other_f0,
                         int other_count) {
    const std::vector<double>& x = signals[own_id];
    for (int n = 1; n <= own_count; ++n) {
      const double f = n * own_f0;
      if (std::abs(std::remainder(f, 840.0)) < 1.0) continue;
      // Its own harmonics at their level: mono = the left ear's phase with the ears' mean
      // magnitude, both 0.05. The mask keeps > 97 % of each partial's power (-0.15 dB), the
      // other talker's leakage into its bins is -39 dB: within 1 dB.
      EXPECT_NEAR(db(amplitude_at(x, f, begin, end) / amplitude), 0.0, 1.0)
          << "F0 " << own_f0 << ", own harmonic " << n;
    }
    for (int n = 1; n <= other_count; ++n) {
      const double f = n * other_f0;
      if (std::abs(std::remainder(f, 840.0)) < 1.0) continue;
      // The other talker's harmonics: each bin goes to the peak whose main lobe puts more power
      // there, so a partial 2.56 bins (30 Hz) from an own harmonic leaks |W(2.08)|^2 = -39 dB;
      // the others are further. Bound: -20 dB.
      EXPECT_LT(db(amplitude_at(x, f, begin, end) / amplitude), -20.0)
          << "F0 " << own_f0 << ", the other's harmonic " << n << " (" << f << " Hz)";
    }
  };
  score(track_a, 120.0, 12, 210.0, 8);
  score(track_b, 210.0, 8, 120.0, 12);
}

TEST(Separation, AnUnmaskedTrackIsTheInputItself) {
  // A single complex, equal at both ears (tau = 0): its separated signal matches the left ear's
  // complex sample by sample on the steady part, to the noise and the masking of the floor's
  // bins between the harmonics (40 dB per-bin SNR): residual below -25 dB.
  const std::size_t onset = kRate / 2;
  test::Stereo clean(2 * kRate);
  test::add_partials(clean, test::harmonic_partials(200.0, 10, 0.05), 0.0, kRate, onset,
                     clean.size());
  test::Stereo s = clean;
  test::add_white_noise(s, std::sqrt(0.05 * 0.05 * 4096 / 6.0 / 1e4), 42);
  test::FrontEnd fe;
  fe.separate = true;
  const auto run = fe.run(s.interleaved());
  std::map<std::uint64_t, std::vector<double>> signals;
  for (const SeparatedChunk& c : run.chunks) {
    auto& x = signals[c.track_id];
    x.resize(s.size(), 0.0);
    for (std::size_t i = 0; i < c.samples.size() && c.first_sample_index + i < x.size(); ++i) {
      x[c.first_sample_index + i] += c.samples[i];
    }
  }
  ASSERT_EQ(signals.size(), 1U);
  const std::vector<double>& x = signals.begin()->second;
  double err = 0.0;
  double ref = 0.0;
  for (std::size_t i = onset + kRate / 5; i + 4096 < s.size(); ++i) {
    err += (x[i] - clean.left[i]) * (x[i] - clean.left[i]);
    ref += clean.left[i] * clean.left[i];
  }
  EXPECT_LT(10.0 * std::log10(err / ref), -25.0);
  // Chunks are contiguous per track and stamped with the capture time of their first sample.
  std::map<std::uint64_t, std::uint64_t> next;
  for (const SeparatedChunk& c : run.chunks) {
    if (next.count(c.track_id) != 0) {
      EXPECT_EQ(c.first_sample_index, next[c.track_id]);
    }
    next[c.track_id] = c.first_sample_index + c.samples.size();
    // (to 1 ns: the blocks' stamps and the offsets in them are each truncated)
    EXPECT_NEAR(c.capture_time_ns, sources::frame_offset_ns(c.first_sample_index, kRate), 1);
  }
}

}  // namespace
}  // namespace sigtrack::audition

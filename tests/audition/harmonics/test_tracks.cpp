// F0 tracks over the whole front end (STFT -> peaks -> groups -> tracks) on synthetic binaural
// signals: one complex with an interaural delay, two at once, the voiced gate against white
// noise, low SNR and a slow fade-in, and track continuity across gaps.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <vector>

#include "../spectrum/test_signals.hpp"
#include "front_end.hpp"

namespace sigtrack::audition {
namespace {

constexpr int kRate = 48000;
constexpr int kFrame = 4096;
constexpr double kBinHz = 48000.0 / 4096.0;

bool inside(const F0TrackUpdate& u, std::size_t begin, std::size_t end) {
  return u.first_sample_index >= begin && u.first_sample_index + kFrame <= end;
}

// sigma of white noise for which a partial of `amplitude` is `snr_db` over the per-bin floor.
double sigma_for(double amplitude, double snr_db) {
  return std::sqrt(amplitude * amplitude * kFrame / 6.0 / std::pow(10.0, snr_db / 10.0));
}

TEST(F0Tracks, OneComplexIsOneVoicedTrackWhoseEvidenceHoldsItsInterauralDelay) {
  // F0 150 Hz, harmonics 1..10 of amplitude 0.05 from 0.5 s to 2 s, 40 dB over the per-bin noise;
  // the right ear 0.25 ms late (IPD = +2 pi f tau, a source on the left).
  const double f0 = 150.0;
  const double tau = 0.25e-3;
  const std::size_t onset = kRate / 2;
  test::Stereo s(2 * kRate);
  test::add_white_noise(s, sigma_for(0.05, 40.0), 31);
  test::add_partials(s, test::harmonic_partials(f0, 10, 0.05), tau, kRate, onset, s.size());
  const test::FrontEnd fe;
  const auto run = fe.run(s.interleaved());

  std::set<std::uint64_t> voiced_ids;
  std::uint64_t id = 0;
  int checked = 0;
  for (const auto& frame : run.updates) {
    for (const F0TrackUpdate& u : frame) {
      if (u.voiced) voiced_ids.insert(u.track_id);
      if (!inside(u, onset, s.size())) continue;
      if (id == 0) id = u.track_id;
      // One track all along: the same id in every frame.
      EXPECT_EQ(u.track_id, id);
      // Its onset: the first frame holding the complex overlaps the onset, so it starts at most
      // one frame length before it.
      EXPECT_LE(u.onset_time_ns, sources::frame_offset_ns(onset, kRate));
      EXPECT_GE(u.onset_time_ns, sources::frame_offset_ns(onset - kFrame, kRate));
      // F0 within 1 % (the least-squares fit over 10 peaks of 0.35 Hz error each is far better).
      EXPECT_NEAR(u.group.f0_hz, f0, 0.01 * f0);
      EXPECT_TRUE(u.voiced) << "frame " << u.frame_index << ", " << u.frames << " frames";
      // Harmonics 1..10, and now and then a noise peak that happens to sit on a higher slot
      // (noise makes < 0.05 peaks per frame, 12 % of them within 0.06 F0 of a slot: such a bin
      // holds at most 2 of the window's 8 frames).
      ASSERT_GE(u.evidence.harmonics.size(), 10U);
      for (std::size_t i = 0; i < u.evidence.harmonics.size(); ++i) {
        const int n = u.harmonic_numbers[i];
        const InterauralBin& b = u.evidence.harmonics[i];
        if (i >= 10) {
          EXPECT_GT(n, 10);
          EXPECT_LE(b.frames, 2) << "harmonic " << n;
          continue;
        }
        EXPECT_EQ(n, static_cast<int>(i) + 1);
        // 240 ms at 30 ms cycles: the last 8 frames (fewer at the track's start).
        EXPECT_EQ(b.frames, std::min(u.frames, 8));
        EXPECT_NEAR(b.frequency_hz, n * f0, 0.03 * kBinHz);
        // The accumulated cross-spectrum's phase is 2 pi f tau: one frame's 0.01 rad noise
        // (40 dB SNR per bin, test_peaks), averaged over up to 8 frames; 0.03 rad.
        EXPECT_NEAR(test::wrapped(std::arg(b.cross), 2.0 * std::numbers::pi * n * f0 * tau), 0.0,
                    0.03)
            << "harmonic " << n;
        EXPECT_NEAR(10.0 * std::log10(b.power_left / b.power_right), 0.0, 0.3);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
  EXPECT_EQ(voiced_ids.size(), 1U);
}

TEST(F0Tracks, TwoComplexesAtOnceAreTwoTracksWithTheirF0sAndDelays) {
  // 120 Hz (12 harmonics, tau +0.3 ms) and 210 Hz (8 harmonics, tau -0.2 ms) together. Their
  // combs meet at the multiples of 840 Hz (7 x 120 = 4 x 210; 1680 = 8 x 210 = 14 x 120), which
  // mix both delays: the phase check takes each talker's own partials only.
  const std::size_t onset = kRate / 2;
  test::Stereo s(2 * kRate);
  test::add_white_noise(s, sigma_for(0.05, 40.0), 32);
  test::add_partials(s, test::harmonic_partials(120.0, 12, 0.05), 0.3e-3, kRate, onset, s.size());
  test::add_partials(s, test::harmonic_partials(210.0, 8, 0.05), -0.2e-3, kRate, onset, s.size());
  const test::FrontEnd fe;
  const auto run = fe.run(s.interleaved());

  int frames_checked = 0;
  for (const auto& frame : run.updates) {
    std::vector<const F0TrackUpdate*> voiced;
    for (const F0TrackUpdate& u : frame) {
      if (u.voiced && inside(u, onset, s.size())) voiced.push_back(&u);
    }
    if (frame.empty() || !inside(frame.front(), onset + 4 * 1440, s.size())) continue;
    ++frames_checked;
    ASSERT_EQ(voiced.size(), 2U) << "frame " << frame.front().frame_index;
    for (const F0TrackUpdate* u : voiced) {
      const bool low = u->group.f0_hz < 165.0;
      const double f0 = low ? 120.0 : 210.0;
      const double tau = low ? 0.3e-3 : -0.2e-3;
      EXPECT_NEAR(u->group.f0_hz, f0, 0.01 * f0);
      const int own_count = low ? 12 : 8;
      int own_seen = 0;
      for (std::size_t i = 0; i < u->evidence.harmonics.size(); ++i) {
        const InterauralBin& b = u->evidence.harmonics[i];
        const int n = u->harmonic_numbers[i];
        const bool shared = std::abs(std::remainder(n * f0, 840.0)) < 1.0;
        if (n > own_count || shared) continue;  // the other's partial or a noise peak
        ++own_seen;
        // A neighbour of the other talker 30 Hz away leaks -39 dB into the bin (0.012 rad):
        // 0.05 rad.
        EXPECT_NEAR(test::wrapped(std::arg(b.cross), 2.0 * std::numbers::pi * b.frequency_hz * tau),
                    0.0, 0.05)
            << "F0 " << f0 << " harmonic " << n;
      }
      EXPECT_EQ(own_seen, low ? 11 : 6) << "F0 " << f0;  // 12 - {840}, 8 - {840, 1680}
    }
  }
  EXPECT_GT(frames_checked, 30);
}

TEST(F0Tracks, WhiteNoiseAloneGivesAlmostNoVoicedTrack) {
  // 30 s of white noise, independent in the ears. Random peaks (about 0.1 per frame over the
  // floor) rarely fit an F0 three at a time, and the gate wants 3 frames of continuity, 12 dB
  // and an onset. The budget for false sound events is 1 per 10 s: at most 3 voiced
  // updates here.
  test::Stereo s(30 * kRate);
  test::add_white_noise(s, 0.01, 33);
  const test::FrontEnd fe;
  const auto run = fe.run(s.interleaved(), 4800);
  int groups = 0;
  int voiced = 0;
  for (const auto& frame : run.updates) {
    for (const F0TrackUpdate& u : frame) {
      ++groups;
      if (u.voiced) ++voiced;
    }
  }
  EXPECT_LE(voiced, 3) << groups << " groups in " << run.updates.size() << " frames";
}

TEST(F0Tracks, TheGateRejectsAComplexJustAboveTheNoise) {
  // Per-bin SNR 6 dB: peaks appear (those the noise lifts over 8 dB) and may group, but the
  // group's power over the floor stays below the gate's 12 dB. The same complex at 30 dB is
  // voiced (the control).
  for (const double snr_db : {6.0, 30.0}) {
    const std::size_t onset = kRate / 2;
    test::Stereo s(3 * kRate);
    test::add_white_noise(s, sigma_for(0.05, snr_db), 34);
    test::add_partials(s, test::harmonic_partials(180.0, 12, 0.05), 0.0, kRate, onset, s.size());
    const test::FrontEnd fe;
    const auto run = fe.run(s.interleaved());
    int voiced = 0;
    for (const auto& frame : run.updates) {
      for (const F0TrackUpdate& u : frame) voiced += u.voiced ? 1 : 0;
    }
    if (snr_db < 10.0) {
      EXPECT_EQ(voiced, 0) << "at " << snr_db << " dB";
    } else {
      EXPECT_GT(voiced, 60) << "at " << snr_db << " dB";  // 2.5 s = 83 frames minus the onset
    }
  }
}

// Hand-made peak frames for the gate's rules: the harmonics 1..count of f0, each `snr_db` over
// a floor of 1e-6 and risen by `rise_db`, both ears equal.
PeakFrame synthetic_frame(std::uint64_t index, double f0, int count, double snr_db,
                          double rise_db) {
  PeakFrame f;
  f.frame_index = index;
  f.first_sample_index = index * 1440;
  f.capture_time_ns = static_cast<clock::Nanos>(index) * 30'000'000;
  f.centre_time_ns = f.capture_time_ns + 42'666'666;
  for (int n = 1; n <= count; ++n) {
    SpectralPeak p;
    p.frequency_hz = n * f0;
    p.bin = static_cast<int>(std::lround(p.frequency_hz / kBinHz));
    p.floor_power = 1e-6;
    p.power = 1e-6 * std::pow(10.0, snr_db / 10.0);
    p.snr_db = snr_db;
    p.rise_db = rise_db;
    p.left = p.right = std::sqrt(p.power);
    f.peaks.push_back(p);
  }
  return f;
}

TEST(F0Tracks, TheGateWantsAnOnsetSnrAndContinuity) {
  const HarmonicsConfig config;  // 3 frames, 12 dB, a 3 dB rise within the first 3 frames
  // Onset: a group that rose 10 dB in its first frame is voiced from its third; one that rose
  // only 1 dB in each of its first three frames never is (a slowly swelling sound).
  for (const double rise_db : {10.0, 1.0}) {
    HarmonicTracker tracker(config, 0.03);
    for (std::uint64_t m = 0; m < 10; ++m) {
      const double rise = m == 0 ? rise_db : (m < 3 ? 1.0 : 0.0);
      const auto updates = tracker.process(synthetic_frame(m, 200.0, 8, 25.0, rise));
      ASSERT_EQ(updates.size(), 1U);
      EXPECT_EQ(updates[0].frames, static_cast<int>(m) + 1);
      const bool expected = rise_db > 3.0 && m >= 2;
      EXPECT_EQ(updates[0].voiced, expected) << "rise " << rise_db << ", frame " << m;
    }
  }
  // SNR: 11 dB over the floor (< 12) is never voiced; 13 dB is.
  for (const double snr_db : {11.0, 13.0}) {
    HarmonicTracker tracker(config, 0.03);
    bool voiced = false;
    for (std::uint64_t m = 0; m < 10; ++m) {
      for (const auto& u : tracker.process(synthetic_frame(m, 200.0, 8, snr_db, 20.0))) {
        voiced = voiced || u.voiced;
      }
    }
    EXPECT_EQ(voiced, snr_db > 12.0) << snr_db << " dB";
  }
  // Continuity: two frames are not enough, whatever their SNR and onset.
  HarmonicTracker tracker(config, 0.03);
  for (std::uint64_t m = 0; m < 2; ++m) {
    for (const auto& u : tracker.process(synthetic_frame(m, 200.0, 8, 40.0, 40.0))) {
      EXPECT_FALSE(u.voiced);
    }
  }
}

TEST(F0Tracks, AGlidingVoiceStaysOneTrackAndAnOctaveJumpDoesNot) {
  HarmonicTracker tracker(HarmonicsConfig{}, 0.03);
  std::uint64_t id = 0;
  // 240 -> 200 Hz in steps of 5 %: within the 15 % continuity, one track.
  double f0 = 240.0;
  std::uint64_t m = 0;
  for (; m < 4; ++m, f0 *= 0.95) {
    const auto u = tracker.process(synthetic_frame(m, f0, 8, 25.0, 20.0));
    ASSERT_EQ(u.size(), 1U);
    if (m == 0) id = u[0].track_id;
    EXPECT_EQ(u[0].track_id, id) << "frame " << m;
  }
  // Down an octave: a new track (the old one lives on in its gap, then ends).
  const auto u = tracker.process(synthetic_frame(m, f0 / 2.0, 8, 25.0, 20.0));
  ASSERT_EQ(u.size(), 1U);
  EXPECT_NE(u[0].track_id, id);
  EXPECT_EQ(u[0].frames, 1);
  EXPECT_EQ(tracker.live_track_ids().size(), 2U);
  for (int k = 1; k <= 3; ++k) tracker.process(synthetic_frame(m + k, f0 / 2.0, 8, 25.0, 0.0));
  EXPECT_EQ(tracker.live_track_ids().size(), 1U);  // max_gap_frames = 2 exceeded
}

TEST(F0Tracks, AShortGapKeepsTheTrackAndALongOneStartsANewTrack) {
  // The complex stops for 120 ms (about 1 frame without it: windows are 85 ms) and later for
  // 400 ms (about 10 frames, more than max_gap_frames = 2).
  const std::size_t a0 = kRate / 2;
  const std::size_t a1 = a0 + kRate;               // stop 120 ms
  const std::size_t b0 = a1 + kRate * 120 / 1000;  // ...until here
  const std::size_t b1 = b0 + kRate;               // stop 400 ms
  const std::size_t c0 = b1 + kRate * 400 / 1000;
  const std::size_t c1 = c0 + kRate;
  test::Stereo s(c1);
  test::add_white_noise(s, sigma_for(0.05, 30.0), 36);
  const auto partials = test::harmonic_partials(160.0, 10, 0.05);
  test::add_partials(s, partials, 0.0, kRate, a0, a1);
  test::add_partials(s, partials, 0.0, kRate, b0, b1);
  test::add_partials(s, partials, 0.0, kRate, c0, c1);
  const test::FrontEnd fe;
  const auto run = fe.run(s.interleaved());
  std::set<std::uint64_t> ids_a;
  std::set<std::uint64_t> ids_b;
  std::set<std::uint64_t> ids_c;
  for (const auto& frame : run.updates) {
    for (const F0TrackUpdate& u : frame) {
      if (inside(u, a0, a1)) ids_a.insert(u.track_id);
      if (inside(u, b0, b1)) ids_b.insert(u.track_id);
      if (inside(u, c0, c1)) ids_c.insert(u.track_id);
    }
  }
  ASSERT_EQ(ids_a.size(), 1U);
  ASSERT_EQ(ids_b.size(), 1U);
  ASSERT_EQ(ids_c.size(), 1U);
  EXPECT_EQ(*ids_a.begin(), *ids_b.begin());
  EXPECT_GT(*ids_c.begin(), *ids_b.begin());  // a new track, a later id
}

}  // namespace
}  // namespace sigtrack::audition

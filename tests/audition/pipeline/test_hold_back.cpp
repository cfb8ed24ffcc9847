// The voicing gate's hold-back (audition.voicing.hold_back_ms): a track's frames before it
// passes the gate are emitted when it passes, each stamped with its own frame's capture time, as
// far back as the bound allows; without it the first min_track_frames - 1 frames of a voiced run
// give no event.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "sigtrack/audition/audition_pipeline.hpp"

namespace sigtrack::audition {
namespace {

constexpr int kFs = 48000;
constexpr double kToneStartS = 0.6;  // after 0.6 s of noise the floor has settled
constexpr double kToneS = 0.8;

// Weak white noise throughout, a harmonic complex (F0 150 Hz, 10 harmonics, equal in both ears:
// a talker ahead) from kToneStartS on.
sources::AudioBlock scene() {
  const auto total = static_cast<std::size_t>((kToneStartS + kToneS + 0.3) * kFs);
  sources::AudioBlock b;
  b.format = {kFs, 2};
  b.capture_time_ns = 0;
  b.samples.resize(2 * total);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0F, 1e-4F);
  for (std::size_t i = 0; i < total; ++i) {
    const double t = static_cast<double>(i) / kFs;
    double s = 0.0;
    if (t >= kToneStartS && t < kToneStartS + kToneS) {
      for (int n = 1; n <= 10; ++n)
        s += 0.01 / n * std::sin(2.0 * std::numbers::pi * 150.0 * n * t);
    }
    b.samples[2 * i] = static_cast<float>(s) + noise(rng);
    b.samples[2 * i + 1] = static_cast<float>(s) + noise(rng);
  }
  return b;
}

struct ToneRun {
  std::vector<v1::SoundEvent> events;  // of the tone's track (the one with most events)
  AuditionStats stats;
  clock::Nanos hop_ns = 0;
};

ToneRun run(double hold_back_ms, int min_track_frames) {
  AuditionConfig c;
  c.harmonics.voicing.hold_back_ms = hold_back_ms;
  c.harmonics.voicing.min_track_frames = min_track_frames;
  AuditionPipeline p(c, {kFs, 2});
  std::vector<v1::SoundEvent> all;
  p.process(scene(), all);
  ToneRun r;
  r.stats = p.stats();
  r.hop_ns = static_cast<clock::Nanos>(std::llround(1e9 * p.hop_samples() / kFs));
  std::map<std::uint64_t, int> per_track;
  for (const auto& e : all) ++per_track[e.track_id()];
  std::uint64_t tone = 0;
  int most = 0;
  for (const auto& [id, n] : per_track)
    if (n > most) most = n, tone = id;
  for (const auto& e : all)
    if (e.track_id() == tone) r.events.push_back(e);
  return r;
}

TEST(HoldBack, ATracksFirstFramesAreEmittedWhenItPassesTheGate) {
  const ToneRun r = run(100.0, 3);  // config/sound.yaml: 100 ms, 3 frames
  ASSERT_GE(r.events.size(), 10U);
  // The first event is the track's first frame (its onset), the next ones follow hop by hop:
  // each with its own frame's capture time, none missing, none twice.
  EXPECT_EQ(r.events.front().header().capture_time_ns(), r.events.front().onset_time_ns());
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(r.events[i].header().capture_time_ns() - r.events[i - 1].header().capture_time_ns(),
              r.hop_ns)
        << "event " << i;
  }
  // The tone starts within the onset frame's span (frames are 4096 samples, 85 ms).
  const double onset_s = static_cast<double>(r.events.front().onset_time_ns()) / 1e9;
  EXPECT_GT(onset_s, kToneStartS - 4096.0 / kFs);
  EXPECT_LT(onset_s, kToneStartS);
  // Two frames held back (min_track_frames - 1) for this track.
  EXPECT_GE(r.stats.held_back_events, 2U);
}

TEST(HoldBack, WithoutItTheFirstEventComesAtTheGate) {
  const ToneRun r = run(0.0, 3);
  ASSERT_GE(r.events.size(), 10U);
  EXPECT_EQ(r.events.front().header().capture_time_ns() - r.events.front().onset_time_ns(),
            2 * r.hop_ns);  // the third frame of the track
  EXPECT_EQ(r.stats.held_back_events, 0U);
  // Same tone with the hold-back: exactly those two frames more.
  EXPECT_EQ(run(100.0, 3).events.size(), r.events.size() + 2);
}

TEST(HoldBack, IsBoundedByHoldBackMs) {
  // A gate of 6 frames and 100 ms of hold-back (3 whole 30 ms frames): the frames 1-2 of the
  // track are too old when it passes at frame 6; frames 3-5 are emitted.
  const ToneRun r = run(100.0, 6);
  ASSERT_GE(r.events.size(), 10U);
  EXPECT_EQ(r.events.front().header().capture_time_ns() - r.events.front().onset_time_ns(),
            2 * r.hop_ns);
}

}  // namespace
}  // namespace sigtrack::audition

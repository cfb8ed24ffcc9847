// The harness of sig-sound's end-to-end tests checked on its own, without sig-sound: the scorer
// on hand-made events (expected values counted by hand), the voicing rule on signals whose
// voicing is known, the rendered scene's truth (the leading ear, the SNR of the written WAV) and
// the motor log.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sound_scenes.hpp"

namespace sigtrack::audition::apptest {
namespace {

// A scene of two talkers with known voicing and directions, and no audio (the scorer only
// needs the truth).
Scene truth_only(std::vector<std::vector<bool>> voiced, std::vector<double> azimuths_deg,
                 double duration_s) {
  Scene s;
  s.spec.duration_s = duration_s;
  for (double az : azimuths_deg) {
    Talker t;
    t.start_s = 0.0;
    t.seconds = duration_s;
    t.room_azimuth_deg = az;
    s.spec.talkers.push_back(t);
  }
  s.voiced = std::move(voiced);
  return s;
}

Event ev(double t_s, double az, double power_db) {
  Event e;
  e.time_s = t_s;
  e.capture_s = t_s;
  e.azimuth_deg = az;
  e.power_db = power_db;
  return e;
}

TEST(Scorer, OneDirectionPerTalkerPerBlockTheStrongest) {
  // 0.5 s = 5 blocks. Talker 0 at +30 voiced in blocks 0-3, talker 1 at -30 in blocks 1-2.
  const Scene s = truth_only({{true, true, true, true, false}, {false, true, true, false, false}},
                             {30, -30}, 0.5);
  const std::vector<Event> events = {
      ev(0.02, 32, -20), ev(0.05, 60, -30),   // block 0: talker 0 scored (2 deg); 60 is false
      ev(0.12, 28, -25), ev(0.15, -31, -22),  // block 1: both reported
      ev(0.18, 45, -10),                      // block 1: the strongest near talker 0, 15 deg off
      ev(0.25, -34, -20),                     // block 2: talker 1 only
      // block 3: no event; block 4: unvoiced, one event (a candidate false alarm)
      ev(0.45, 30, -40)};
  const SceneScore sc = score(s, events);
  ASSERT_EQ(sc.talkers.size(), 2U);
  const auto& a = sc.talkers[0];
  EXPECT_EQ(a.voiced_blocks, 4U);
  EXPECT_EQ(a.blocks_with_event, 2U);  // blocks 0 and 1 (block 2 has no event near +30)
  EXPECT_EQ(a.blocks_within, 1U);      // block 0 (2 deg); block 1's strongest is 45 (15 deg)
  ASSERT_EQ(a.abs_error_deg.size(), 2U);
  EXPECT_DOUBLE_EQ(a.abs_error_deg[0], 2.0);
  EXPECT_DOUBLE_EQ(a.abs_error_deg[1], 15.0);
  const auto& b = sc.talkers[1];
  EXPECT_EQ(b.voiced_blocks, 2U);
  EXPECT_EQ(b.blocks_within, 2U);  // -31 and -34
  EXPECT_DOUBLE_EQ(b.mae_deg(), 2.5);
  EXPECT_EQ(sc.events, 7U);
  EXPECT_EQ(sc.candidate_false_alarms, 7U - 4U);  // 4 scored (a: 2, b: 2)
  EXPECT_EQ(sc.false_sources, 1U);                // 60 deg: 30 from +30, 90 from -30
  EXPECT_EQ(sc.both_voiced_blocks, 2U);           // blocks 1 and 2
  EXPECT_EQ(sc.all_reported_blocks, 0U);          // block 1: a is 15 off; block 2: a missing
  EXPECT_DOUBLE_EQ(sc.share_within(), 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(sc.false_sources_per_10s(), 10.0 * 1 / 0.5);
}

TEST(Scorer, EventsWhenNobodySpeaksAreFalseSources) {
  Scene s = truth_only({{false, false, false}}, {0}, 0.3);
  s.spec.talkers[0].start_s = 0.2;
  s.spec.talkers[0].seconds = 0.05;
  const SceneScore sc = score(s, {ev(0.05, 0, -20), ev(0.25, 0, -20)});
  EXPECT_EQ(sc.false_sources, 1U);           // 0.05 s: before the talker starts; 0.25 s: speaking
  EXPECT_EQ(sc.candidate_false_alarms, 2U);  // no voiced block: nothing is scored
}

TEST(Scorer, TalkersInTurnAreNotSimultaneousAndIncludeLimitsTheScoredTime) {
  // Talker 0 at -40 speaks 0.0-0.3 s, talker 1 at +40 speaks 0.3-0.6 s: never both at once.
  Scene s =
      truth_only({{true, true, true, false, false, false}, {false, false, false, true, true, true}},
                 {-40, 40}, 0.6);
  s.spec.talkers[0].seconds = 0.3;
  s.spec.talkers[1].start_s = 0.3;
  s.spec.talkers[1].seconds = 0.3;
  const std::vector<Event> events = {ev(0.05, -41, -20), ev(0.35, 38, -20), ev(0.45, 0, -20)};
  const SceneScore all = score(s, events);
  EXPECT_EQ(all.both_voiced_blocks, 0U);
  EXPECT_EQ(all.false_sources, 1U);  // 0 deg at 0.45 s: 40 from the only talker speaking
  EXPECT_EQ(all.talkers[0].blocks_within, 1U);
  EXPECT_EQ(all.talkers[1].blocks_within, 1U);
  ScoreOptions second_half;
  second_half.include = [](double t) { return t >= 0.3; };
  const SceneScore half = score(s, events, second_half);
  EXPECT_EQ(half.events, 2U);
  EXPECT_EQ(half.talkers[0].voiced_blocks, 0U);
  EXPECT_EQ(half.talkers[1].voiced_blocks, 3U);
  EXPECT_NEAR(half.duration_s, 0.3, 1e-9);
  EXPECT_EQ(half.false_sources, 1U);
}

TEST(Scorer, TruthFollowsTheBodyYaw) {
  Scene s = truth_only({{true, true}}, {30}, 0.2);
  s.spec.body_yaw_deg_at = [](double t) { return 100.0 * t; };  // 100 deg/s
  EXPECT_DOUBLE_EQ(s.truth_azimuth_deg(0, 0.1), 20.0);
  EXPECT_NEAR(s.body_yaw_rate_deg_s(0.05), 100.0, 1e-6);
  const SceneScore sc = score(s, {ev(0.05, 25, -20), ev(0.15, 15, -20)});
  EXPECT_EQ(sc.talkers[0].blocks_within, 2U);
  EXPECT_NEAR(sc.mae_deg(), 0.0, 1e-9);
}

std::vector<float> harmonic_tone(double f0_hz, double seconds, std::uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  std::vector<double> phases(10);
  for (auto& p : phases) p = phase(rng);
  std::vector<float> x(static_cast<std::size_t>(seconds * kFs));
  for (std::size_t i = 0; i < x.size(); ++i) {
    double v = 0.0;
    for (int h = 1; h <= 10 && h * f0_hz < 3500; ++h)
      v += std::sin(2.0 * std::numbers::pi * h * f0_hz * static_cast<double>(i) / kFs +
                    phases[h - 1]) /
           h;
    x[i] = static_cast<float>(0.05 * v);
  }
  return x;
}

TEST(VoicingRule, HarmonicToneIsVoicedNoiseAndSilenceAreNot) {
  // 0.0-0.5 s a 120 Hz harmonic tone, 0.5-1.0 s white noise as loud, 1.0-1.5 s silence.
  std::vector<float> x = harmonic_tone(120.0, 0.5, 1);
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0F, 0.05F);
  for (int i = 0; i < kFs / 2; ++i) x.push_back(g(rng));
  x.resize(x.size() + kFs / 2, 0.0F);
  const auto v = voiced_blocks(x, 15);
  for (int b = 0; b < 15; ++b) EXPECT_EQ(v[b], b < 5) << "block " << b;
}

TEST(VoicingRule, QuietTailsOfSpeechAreNotVoiced) {
  // A loud tone then the same tone 40 dB down: below the 20 dB window of the loud speech.
  std::vector<float> x = harmonic_tone(200.0, 0.5, 2);
  for (int i = 0; i < kFs / 2; ++i) x.push_back(0.01F * x[static_cast<std::size_t>(i)]);
  const auto v = voiced_blocks(x, 10);
  for (int b = 0; b < 10; ++b) EXPECT_EQ(v[b], b < 5) << "block " << b;
}

TEST(VoicingRule, RecordedSpeechIsPartlyVoiced) {
  SceneSpec spec;
  spec.duration_s = 3.0;
  spec.rt60_s = 0.0;
  spec.talkers.push_back({"en_US_f_Allison", 20, 0.0, 3.0, 0.0, 1.5});
  const Scene scene = render_scene(spec);
  std::size_t voiced = 0;
  for (bool b : scene.voiced[0]) voiced += b ? 1 : 0;
  // Prompts hold pauses and consonants: some blocks, not all (a rule marking everything or
  // nothing voiced would be useless).
  EXPECT_GT(voiced, 5U);
  EXPECT_LT(voiced, 28U);
}

// Lag of the right ear behind the left (samples) by cross-correlation within +-40 samples.
int right_lag(const std::vector<float>& l, const std::vector<float>& r) {
  int best = 0;
  double best_v = -1e300;
  for (int d = -40; d <= 40; ++d) {
    double s = 0;
    for (std::size_t i = 40; i + 40 < l.size(); ++i) s += static_cast<double>(l[i]) * r[i + d];
    if (s > best_v) {
      best_v = s;
      best = d;
    }
  }
  return best;
}

TEST(RenderedScene, TheNearEarLeadsAndTheWavHasTheAskedSnr) {
  for (Head head : {Head::kKemar, Head::kSphere}) {
    for (double az : {60.0, -60.0}) {
      SceneSpec spec;
      spec.head = head;
      spec.rt60_s = 0.1;
      spec.duration_s = 2.0;
      spec.talkers.push_back({"en_US_f_Allison", 30, 0.0, 2.0, az, 1.5});
      const Scene scene = render_scene(spec);
      // 60 deg: about 0.5 ms (DATA.md: KEMAR 0.52 ms) = 24 samples at 48 kHz, left ear first for
      // positive azimuths (REP 103: left). +-8 samples covers both heads and the room.
      const int lag = right_lag(scene.left, scene.right);
      EXPECT_NEAR(lag, az > 0 ? 24 : -24, 8) << head_name(head) << " " << az;

      testing::TempDir dir("sound-scenes");
      write_scene_wav(scene, dir / "x.wav", {.snr_db = 10.0});
      SF_INFO info{};
      SNDFILE* f = sf_open((dir / "x.wav").c_str(), SFM_READ, &info);
      ASSERT_NE(f, nullptr);
      ASSERT_EQ(info.channels, 2);
      ASSERT_EQ(info.samplerate, kFs);
      std::vector<float> data(static_cast<std::size_t>(info.frames) * 2);
      sf_readf_float(f, data.data(), info.frames);
      sf_close(f);
      // The noise is what was added: file minus the clean render; its RMS relative to the
      // speech RMS must be -10 dB (Gaussian noise over 2 s x 2 ears: within 0.1 dB).
      double noise = 0.0;
      for (std::size_t i = 0; i < scene.left.size(); ++i) {
        const double dl = data[2 * i] - scene.left[i];
        const double dr = data[2 * i + 1] - scene.right[i];
        noise += dl * dl + dr * dr;
      }
      const double noise_rms = std::sqrt(noise / (2.0 * static_cast<double>(scene.left.size())));
      EXPECT_NEAR(20.0 * std::log10(scene.speech_rms / noise_rms), 10.0, 0.1);
    }
  }
}

TEST(MotorLog, HoldsTheRenderingsYawAndRate) {
  Scene s = empty_scene(1.0);
  s.spec.body_yaw_deg_at = [](double t) { return 20.0 * t; };
  testing::TempDir dir("sound-scenes");
  write_motor_log(s, dir / "motor.jsonl");
  auto reader = eventlog::open_log_reader((dir / "motor.jsonl").string());
  int n = 0;
  while (auto rec = reader->next()) {
    ASSERT_EQ(rec->type, v1::MOTOR_STATE);
    const auto msg = eventlog::parse_event(*rec);
    const auto& m = static_cast<const v1::MotorState&>(*msg);
    const double t = static_cast<double>(m.header().capture_time_ns()) / 1e9;
    EXPECT_NEAR(t, 0.1 * n, 1e-9);
    EXPECT_NEAR(m.body_yaw_deg(), 20.0 * t, 1e-9);
    EXPECT_NEAR(m.velocity_deg_s(), 20.0, 1e-6);
    ++n;
  }
  EXPECT_FALSE(reader->error());
  EXPECT_EQ(n, 11);  // 0.0, 0.1, ..., 1.0 s
}

}  // namespace
}  // namespace sigtrack::audition::apptest

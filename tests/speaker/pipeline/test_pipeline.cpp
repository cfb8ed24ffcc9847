// The streaming pipeline (speaker/pipeline): its frames are the batch extractor's, decisions come
// every cycle of audio while someone talks and never in silence, times are the source's, any
// input rate and channel count works, and it refuses models it cannot use.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "../support/trained_models.hpp"
#include "sigtrack/speaker/resampler.hpp"
#include "sigtrack/speaker/speaker_pipeline.hpp"

namespace sigtrack::speaker {
namespace {

using testing::five_voices;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

// A small model set, quick to make: 16 Gaussians on the first minute of three voices.
struct Small {
  SpeakerConfig config;
  SpeakerDatabase db;
  std::vector<fs::path> carlo_test;  // held-out files of Carlo
};

const Small& small() {
  static const Small s = [] {
    Small m;
    m.config = testing::shipped_config({{"speaker.gmm_components", "16"}});
    SpeechFeatureExtractor ex(m.config.features);
    m.db.feature_signature = feature_signature(m.config.features);
    std::vector<std::vector<FeatureMatrix>> per_voice;
    std::vector<FeatureMatrix> pooled;
    for (const std::size_t v : {0U, 1U, 2U}) {  // Allison, June, Carlo
      const auto files = testing::voice_files(five_voices()[v], 60.0);
      std::vector<FeatureMatrix> r;
      for (const auto& p : files.train) r.push_back(ex.voiced(testing::load(p), 8000).frames);
      normalise_recordings(r, m.config.features);
      pooled.insert(pooled.end(), r.begin(), r.end());
      per_voice.push_back(std::move(r));
      if (v == 2) m.carlo_test = files.test;
    }
    m.db.ubm = train_background_model(pooled, m.config.background, 0.01);
    EnrolmentConfig e = m.config.enrolment;
    e.min_speech_s = 20.0;  // a minute of prompts holds ~40 s of speech
    for (std::size_t i = 0; i < 3; ++i)
      m.db.speakers.push_back(
          enrol_speaker(five_voices()[i].name, *m.db.ubm, per_voice[i], e, 0.01));
    return m;
  }();
  return s;
}

// Several held-out prompts of Carlo back to back.
std::vector<float> carlo_speech(std::size_t first, std::size_t count) {
  std::vector<float> x;
  for (std::size_t i = first; i < first + count; ++i) {
    const auto p = testing::load(small().carlo_test[i]);
    x.insert(x.end(), p.begin(), p.end());
  }
  return x;
}

std::vector<v1::SpeakerEvent> run(SpeakerPipeline& p, const std::vector<float>& interleaved,
                                  sources::AudioFormat f, std::size_t block_frames,
                                  clock::Nanos start_ns = 0) {
  std::vector<v1::SpeakerEvent> events;
  const auto ch = static_cast<std::size_t>(f.channels);
  const std::size_t frames = interleaved.size() / ch;
  for (std::size_t i = 0; i < frames; i += block_frames) {
    sources::AudioBlock b;
    b.format = f;
    b.first_frame_index = i;
    b.capture_time_ns = start_ns + sources::frame_offset_ns(i, f.sample_rate_hz);
    const std::size_t n = std::min(block_frames, frames - i);
    b.samples.assign(interleaved.begin() + static_cast<long>(i * ch),
                     interleaved.begin() + static_cast<long>((i + n) * ch));
    p.process(b, events);
  }
  p.finish(events);
  return events;
}

std::string best_enrolled(const v1::SpeakerEvent& e) {
  for (const auto& s : e.speakers())
    if (s.name() != kUnknownSpeaker) return s.name();
  return "";
}

// The last decision of a stream is the batch extractor's last window, to float rounding.
TEST(SpeakerPipeline, StreamingFramesAreTheBatchFrames) {
  const auto& m = small();
  const auto x = carlo_speech(3, 1);
  SpeakerPipeline p(m.config, m.db, {8000, 1});
  const auto events = run(p, x, {8000, 1}, 160);
  ASSERT_FALSE(events.empty());
  const auto& last = events.back();
  SpeechFeatureExtractor ex(m.config.features);
  const auto batch = ex.voiced(x, 8000);
  const auto n = static_cast<Eigen::Index>(std::lround(last.voiced_ms() / 10.0));
  ASSERT_GT(n, 50);
  ASSERT_LE(n, batch.frames.rows());
  // The pipeline normalises with the statistics of the last normalisation_window_ms of voiced
  // speech (this prompt is shorter: all of it), or over the window itself.
  std::vector<FeatureMatrix> all = {batch.frames};
  FeatureMatrix w;
  if (m.config.features.normalisation_window_ms > 0.0) {
    ASSERT_LT(static_cast<double>(batch.frames.rows()) * 10.0,
              m.config.features.normalisation_window_ms);
    normalise_recordings(all, m.config.features);
    w = all[0].bottomRows(n);
  } else {
    w = batch.frames.bottomRows(n);
    normalise(w, m.config.features.normalisation);
  }
  const SpeakerIdentifier id(m.db, m.config.identification);
  const auto want = id.identify(w);
  ASSERT_EQ(static_cast<int>(last.speakers_size()), static_cast<int>(want.n_best.size()));
  for (int i = 0; i < last.speakers_size(); ++i) {
    EXPECT_EQ(last.speakers(i).name(), want.n_best[static_cast<std::size_t>(i)].name);
    EXPECT_NEAR(last.log_likelihood_ratios(i),
                want.n_best[static_cast<std::size_t>(i)].llr_per_frame, 1e-4);
  }
  EXPECT_EQ(p.stats().feature_frames, batch.total_frames);
  EXPECT_EQ(static_cast<std::size_t>(p.stats().voiced_frames),
            static_cast<std::size_t>(batch.frames.rows()));
}

TEST(SpeakerPipeline, DecidesEveryCycleWhileSomeoneTalks) {
  const auto& m = small();
  const auto x = carlo_speech(0, 12);
  SpeakerPipeline p(m.config, m.db, {8000, 1});
  const clock::Nanos start = 5'000'000'000;  // the recording starts at 5 s
  const auto events = run(p, x, {8000, 1}, 80, start);
  const double duration_s = static_cast<double>(x.size()) / 8000.0;
  ASSERT_GT(events.size(), static_cast<std::size_t>(duration_s * 5 * 0.5));  // most cycles
  std::vector<clock::Nanos> gaps;
  int carlo = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto& e = events[i];
    EXPECT_EQ(e.header().capture_time_ns(), e.span_end_time_ns());
    EXPECT_EQ(e.header().local_capture_time_ns(), e.span_end_time_ns());
    EXPECT_LT(e.span_start_time_ns(), e.span_end_time_ns());
    EXPECT_GE(e.span_start_time_ns(), start);
    EXPECT_LE(e.span_end_time_ns(), start + static_cast<clock::Nanos>(duration_s * 1e9) + 1);
    EXPECT_GE(e.voiced_ms(), m.config.identification.min_voiced_ms);
    EXPECT_LE(e.voiced_ms(), m.config.identification.window_ms);
    EXPECT_LE(e.speakers_size(), 4);  // 3 speakers + unknown, below the 5-best
    EXPECT_EQ(e.speakers_size(), e.log_likelihood_ratios_size());
    double sum = 0.0;
    for (const auto& s : e.speakers()) sum += s.probability();
    EXPECT_NEAR(sum, 1.0, 1e-9);  // all hypotheses are listed: the posterior sums to 1
    if (best_enrolled(e) == "Carlo") ++carlo;
    if (i > 0)
      gaps.push_back(e.header().capture_time_ns() - events[i - 1].header().capture_time_ns());
  }
  std::sort(gaps.begin(), gaps.end());
  // Decisions every 200 ms of audio (paper 2, Table 2); the frame under a cycle boundary is
  // what an event ends with, so +-10 ms.
  EXPECT_NEAR(static_cast<double>(gaps[gaps.size() / 2]), 200e6, 10e6);
  // A 16-Gaussian model from one minute: Carlo in most of the decisions.
  EXPECT_GE(carlo, static_cast<int>(0.8 * static_cast<double>(events.size())));
}

TEST(SpeakerPipeline, SilenceAndNoiseGiveNoDecision) {
  const auto& m = small();
  std::mt19937 g(1);
  std::normal_distribution<float> n(0.0F, 0.001F);  // -60 dBFS
  std::vector<float> x(8000 * 5);
  for (auto& v : x) v = n(g);
  SpeakerPipeline p(m.config, m.db, {8000, 1});
  EXPECT_TRUE(run(p, x, {8000, 1}, 800).empty());
  EXPECT_EQ(p.stats().voiced_frames, 0U);
}

// 44.1 kHz stereo (the same voice in both ears): resampled, the ears averaged, same answers.
TEST(SpeakerPipeline, TakesAnotherRateAndTwoChannels) {
  const auto& m = small();
  const auto x8 = carlo_speech(0, 6);
  const auto x44 = resample(x8, 8000, 44100);
  std::vector<float> stereo(x44.size() * 2);
  for (std::size_t i = 0; i < x44.size(); ++i) {
    stereo[2 * i] = 0.9F * x44[i];
    stereo[2 * i + 1] = 1.1F * x44[i];
  }
  SpeakerPipeline p(m.config, m.db, {44100, 2});
  const auto events = run(p, stereo, {44100, 2}, 441);
  ASSERT_GT(events.size(), 10U);
  int carlo = 0;
  for (const auto& e : events) carlo += best_enrolled(e) == "Carlo" ? 1 : 0;
  EXPECT_GE(carlo, static_cast<int>(0.8 * static_cast<double>(events.size())));
}

TEST(SpeakerPipeline, AGapInTheInputRestartsTheStream) {
  const auto& m = small();
  const auto x = carlo_speech(0, 2);
  SpeakerPipeline p(m.config, m.db, {8000, 1});
  std::vector<v1::SpeakerEvent> events;
  sources::AudioBlock a;
  a.format = {8000, 1};
  a.samples.assign(x.begin(), x.begin() + static_cast<long>(x.size() / 2));
  p.process(a, events);
  sources::AudioBlock b = a;
  b.first_frame_index = a.samples.size() + 4000;  // half a second lost (an overrun)
  b.capture_time_ns = sources::frame_offset_ns(b.first_frame_index, 8000);
  b.samples.assign(x.begin() + static_cast<long>(x.size() / 2), x.end());
  p.process(b, events);
  p.finish(events);
  EXPECT_EQ(p.stats().gaps, 1U);
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_GE(events[i].span_start_time_ns(), 0);
}

TEST(SpeakerPipeline, WithNobodyEnrolledEveryDecisionIsUnknown) {
  auto db = small().db;
  db.speakers.clear();
  SpeakerPipeline p(small().config, db, {8000, 1});
  const auto events = run(p, carlo_speech(0, 4), {8000, 1}, 800);
  ASSERT_FALSE(events.empty());
  for (const auto& e : events) {
    EXPECT_TRUE(e.unknown());
    ASSERT_EQ(e.speakers_size(), 1);
    EXPECT_EQ(e.speakers(0).name(), "unknown");
    EXPECT_DOUBLE_EQ(e.speakers(0).probability(), 1.0);
  }
}

TEST(SpeakerPipeline, RefusesModelsMadeWithOtherFeatures) {
  auto db = small().db;
  db.feature_signature = "mfcc 16000 Hz, something else";
  try {
    SpeakerPipeline p(small().config, db, {8000, 1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("16000 Hz, something else"));
    EXPECT_THAT(e.what(), HasSubstr(feature_signature(small().config.features)));
  }
  auto no_ubm = small().db;
  no_ubm.ubm.reset();
  no_ubm.speakers.clear();
  EXPECT_THROW(SpeakerPipeline(small().config, no_ubm, {8000, 1}), std::invalid_argument);
}

TEST(SpeakerConfig, ReadsTheShippedFileAndRefusesBadValues) {
  const auto c = testing::shipped_config();
  EXPECT_EQ(c.identification.n_best, 5);              // paper 2 §3.3
  EXPECT_EQ(c.identification.cycle_ms, 200.0);        // paper 2, Table 2
  EXPECT_EQ(c.enrolment.map.relevance_factor, 16.0);  // Reynolds 2000
  try {
    (void)testing::shipped_config({{"speaker.identification.min_voiced_ms", "5000"}});
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "speaker.identification.min_voiced_ms");
  }
}

}  // namespace
}  // namespace sigtrack::speaker

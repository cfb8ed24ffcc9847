// The Speaker module (speaker/, issue 6 "Speed") on one core: the real-time factor of feature
// extraction and scoring with 10 enrolled speakers (aim: >= 100x).
//
// Models: config/speaker.yaml (32 Gaussians, top-5 scoring); the background model by EM on the
// first minute of the five Asterisk voices, ten speakers MAP-adapted to ten other half-minutes of
// them (made before timing). Input: held-out speech of the voices.
//
//   BM_Features          MFCC + deltas of 10 s of 8 kHz speech; x_realtime = audio s per CPU s
//   BM_Vad               WebRTC's voice activity detector over the same 10 s
//   BM_Score2s           one decision: a 2 s window of voiced frames against the 10 speakers
//                        (top-5 and exact); x_realtime = the 200 ms cycle / the decision's time
//   BM_Pipeline48k       the whole pipeline on 48 kHz stereo in 20 ms blocks (mixing,
//                        resampling, VAD, features, a decision every 200 ms);
//                        x_realtime = audio s per CPU s
#include <benchmark/benchmark.h>

#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/sim/voice.hpp"
#include "sigtrack/speaker/enrolment.hpp"
#include "sigtrack/speaker/identifier.hpp"
#include "sigtrack/speaker/resampler.hpp"
#include "sigtrack/speaker/speaker_pipeline.hpp"
#include "sigtrack/speaker/speech_features.hpp"
#include "sigtrack/speaker/vad.hpp"

namespace {

using namespace sigtrack;
using namespace sigtrack::speaker;

const char* const kVoices[] = {"en_US_f_Allison", "fr_CA_f_June", "it_IT_m_Carlo",
                               "ru_RU_f_IvrvoiceRU", "it_IT_f_Menardi"};

std::string voice_dir(int v) { return std::string("/usr/share/asterisk/sounds/") + kVoices[v]; }

const SpeakerConfig& cfg() {
  static const SpeakerConfig c = [] {
    auto doc = config::load_config_file(SIGTRACK_CONFIG_DIR "/speaker.yaml");
    return load_speaker_config(doc.root().section("speaker"), 200.0);
  }();
  return c;
}

struct Setup {
  SpeakerDatabase db;
  std::vector<float> speech8k;  // 10 s of held-out speech
};

const Setup& setup() {
  static const Setup s = [] {
    Setup x;
    SpeechFeatureExtractor ex(cfg().features);
    std::vector<FeatureMatrix> pooled;
    for (int v = 0; v < 5; ++v) {
      const auto a = sim::load_voice(voice_dir(v), 60.0, 0, 8000);
      std::vector<FeatureMatrix> r = {ex.voiced(a, 8000).frames};
      normalise_recordings(r, cfg().features);
      pooled.push_back(std::move(r[0]));
    }
    x.db.feature_signature = feature_signature(cfg().features);
    x.db.ubm = train_background_model(pooled, cfg().background, 0.01);
    EnrolmentConfig e = cfg().enrolment;
    e.min_speech_s = 10.0;
    for (int k = 0; k < 10; ++k) {
      const auto a =
          sim::load_voice(voice_dir(k % 5), 30.0, 100 + 60 * static_cast<std::size_t>(k / 5), 8000);
      std::vector<FeatureMatrix> r = {ex.voiced(a, 8000).frames};
      normalise_recordings(r, cfg().features);
      x.db.speakers.push_back(enrol_speaker("speaker" + std::to_string(k), *x.db.ubm, r, e, 0.01));
    }
    x.speech8k = sim::load_voice(voice_dir(2), 10.0, 300, 8000);
    return x;
  }();
  return s;
}

void BM_Features(benchmark::State& state) {
  const auto& x = setup().speech8k;
  MfccExtractor mfcc(cfg().features.mfcc);
  for (auto _ : state) benchmark::DoNotOptimize(mfcc.compute(x));
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(x.size()) / 8000.0,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Features)->Unit(benchmark::kMillisecond);

void BM_Vad(benchmark::State& state) {
  const auto& x = setup().speech8k;
  for (auto _ : state) {
    VoiceActivityDetector vad(cfg().features.vad, 8000);
    benchmark::DoNotOptimize(vad.label(x));
  }
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(x.size()) / 8000.0,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Vad)->Unit(benchmark::kMillisecond);

void BM_Score2s(benchmark::State& state) {
  IdentificationConfig ic = cfg().identification;
  ic.top_c = static_cast<int>(state.range(0));
  const SpeakerIdentifier id(setup().db, ic);
  SpeechFeatureExtractor ex(cfg().features);
  FeatureMatrix w = ex.voiced(setup().speech8k, 8000).frames.topRows(200);
  normalise(w, cfg().features.normalisation);
  for (auto _ : state) benchmark::DoNotOptimize(id.identify(w));
  // One decision per 200 ms cycle.
  state.counters["x_realtime"] = benchmark::Counter(cfg().identification.cycle_ms / 1000.0,
                                                    benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(ic.top_c == 0 ? "10 speakers, exact"
                               : "10 speakers, top-" + std::to_string(ic.top_c));
}
BENCHMARK(BM_Score2s)->Arg(5)->Arg(0)->Unit(benchmark::kMicrosecond);

void BM_Pipeline48k(benchmark::State& state) {
  const auto x48 = resample(setup().speech8k, 8000, 48000);
  std::vector<float> stereo(x48.size() * 2);
  for (std::size_t i = 0; i < x48.size(); ++i) stereo[2 * i] = stereo[2 * i + 1] = x48[i];
  const std::size_t block = 960;  // 20 ms
  std::size_t decisions = 0;
  for (auto _ : state) {
    SpeakerPipeline p(cfg(), setup().db, {48000, 2});
    std::vector<v1::SpeakerEvent> events;
    for (std::size_t i = 0; i < x48.size(); i += block) {
      sources::AudioBlock b;
      b.format = {48000, 2};
      b.first_frame_index = i;
      b.capture_time_ns = sources::frame_offset_ns(i, 48000);
      const std::size_t n = std::min(block, x48.size() - i);
      b.samples.assign(stereo.begin() + static_cast<long>(2 * i),
                       stereo.begin() + static_cast<long>(2 * (i + n)));
      p.process(b, events);
    }
    p.finish(events);
    decisions = events.size();
  }
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(x48.size()) / 48000.0,
                                                    benchmark::Counter::kIsIterationInvariantRate);
  state.counters["decisions"] = static_cast<double>(decisions);
}
BENCHMARK(BM_Pipeline48k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

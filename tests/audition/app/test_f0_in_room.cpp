// A group's F0 is its talker's, in a room (issue 4, step 3; the association forms sound streams
// by common F0, so a wrong F0 splits one voice into several streams). One talker at a time, a
// KEMAR head in a room of RT60 0.2 s, SNR 20 dB, four voices: two the defaults were never set on
// (fr_CA June, ru_RU), prompts from file 150 on. The real sig-sound runs with each source of F0
// candidates (harmonics.f0_candidates: peaks, and salience, the multi-F0 estimator first).
//
// Truth: the pitch of the DRY recording by normalised autocorrelation (speech_reference.hpp),
// frame by frame on the same 30 ms grid, where that is clearly periodic (> 0.8). The strongest
// event of each frame (by power) is compared with it, within 5 % (as test_speech.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "../harmonics/speech_reference.hpp"
#include "sigtrack/sim/voice.hpp"
#include "sound_scenes.hpp"

namespace sigtrack::audition::apptest {
namespace {

constexpr const char* kTag = "sound-f0";
constexpr double kHopS = 0.03;  // sig-sound's cycle (config/sound.yaml node.cycle_ms)
constexpr int kHop = 1440;
constexpr int kFrame = 4096;
constexpr double kSpeechS = 8.0;
constexpr double kSlotS = 8.4;  // a multiple of the hop, so each talker starts on a frame
constexpr std::size_t kFirstFile = 150;
const std::vector<std::string> kVoices = {"en_US_f_Allison", "it_IT_m_Carlo", "fr_CA_f_June",
                                          "ru_RU_f_IvrvoiceRU"};

struct Agreement {
  int compared = 0;  // frames with a periodic reference and an event
  int agree = 0;
  double share() const { return compared > 0 ? static_cast<double>(agree) / compared : 0.0; }
};

struct Measured {
  std::map<std::string, std::vector<Agreement>> by_source;  // per voice
};

const Measured& measure() {
  static const Measured m = [] {
    SceneSpec spec;
    spec.head = Head::kKemar;
    spec.rt60_s = 0.2;
    spec.seed = 150;
    std::vector<std::vector<test::ReferenceFrame>> reference;
    for (std::size_t i = 0; i < kVoices.size(); ++i) {
      const double start = 0.3 + kSlotS * static_cast<double>(i);
      spec.talkers.push_back(
          {kVoices[i], kFirstFile, start, kSpeechS, -60.0 + 40.0 * static_cast<double>(i), 1.5});
      const std::vector<float> dry =
          sim::load_voice(voice_dir(kVoices[i]), kSpeechS, kFirstFile, 48000.0);
      reference.push_back(test::reference_frames(dry, kFrame, kHop));
    }
    spec.duration_s = 0.3 + kSlotS * static_cast<double>(kVoices.size());
    const Scene scene = render_scene(spec);
    const auto wav = work_dir(kTag) / "one-at-a-time.wav";
    write_scene_wav(scene, wav, {.snr_db = 20.0});
    const std::vector<std::string> sources = {"peaks", "salience"};
    std::vector<RunSpec> runs;
    for (const auto& s : sources) {
      runs.push_back({wav,
                      "f0-" + s,
                      {"--audition.localization.head_model", crossed_head_model(Head::kKemar),
                       "--audition.harmonics.f0_candidates", s}});
    }
    const auto results = run_sig_sound_all(runs, work_dir(kTag));
    Measured out;
    for (std::size_t r = 0; r < results.size(); ++r) {
      if (results[r].exit_code != 0) ADD_FAILURE() << "sig-sound failed:\n" << results[r].err;
      // The strongest event per frame.
      std::map<long, const Event*> strongest;
      for (const Event& e : results[r].events) {
        const long frame = std::lround(e.capture_s / kHopS);
        auto& slot = strongest[frame];
        if (slot == nullptr || e.power_db > slot->power_db) slot = &e;
      }
      std::vector<Agreement> per_voice(kVoices.size());
      for (std::size_t i = 0; i < kVoices.size(); ++i) {
        const long first = std::lround((0.3 + kSlotS * static_cast<double>(i)) / kHopS);
        for (std::size_t f = 0; f < reference[i].size(); ++f) {
          const test::ReferenceFrame& ref = reference[i][f];
          if (ref.periodicity <= 0.8) continue;
          const auto it = strongest.find(first + static_cast<long>(f));
          if (it == strongest.end()) continue;
          ++per_voice[i].compared;
          if (std::abs(it->second->f0_hz / ref.f0_hz - 1.0) < 0.05) ++per_voice[i].agree;
        }
      }
      out.by_source[sources[r]] = per_voice;
    }
    std::printf("F0 of the strongest event within 5 %% of the dry recording's pitch:\n");
    for (const auto& [source, per_voice] : out.by_source) {
      std::printf("  %-9s", source.c_str());
      for (std::size_t i = 0; i < kVoices.size(); ++i) {
        std::printf("  %s %.1f %% of %d", kVoices[i].c_str(), 100.0 * per_voice[i].share(),
                    per_voice[i].compared);
      }
      std::printf("\n");
    }
    std::fflush(stdout);
    return out;
  }();
  return m;
}

TEST(F0InRoom, TheMultiF0EstimatorGivesTheTalkersF0MoreOftenThanPeakCombs) {
  const Measured& m = measure();
  const auto& peaks = m.by_source.at("peaks");
  const auto& salience = m.by_source.at("salience");
  for (std::size_t i = 0; i < kVoices.size(); ++i) {
    SCOPED_TRACE(kVoices[i]);
    ASSERT_GE(salience[i].compared, 50);  // the voice was heard and is periodic often enough
    // Same render, same rule: strictly more often (today 85.5 / 82.4 / 90.0 / 92.5 % against
    // 82.8 / 75.4 / 84.5 / 89.8 %, the voices in kVoices' order; config/sound.yaml's direction
    // clusters act on the estimator's F0s only, so they leave the peaks run as it was).
    EXPECT_GT(salience[i].share(), peaks[i].share());
    // And at least the 75 % test_speech.cpp asks of dry speech.
    EXPECT_GE(salience[i].share(), 0.75);
  }
}

}  // namespace
}  // namespace sigtrack::audition::apptest

// The front end on recorded speech (Debian's Asterisk prompts, two professional voices, 8 kHz,
// resampled to 48 kHz with libsoxr by sim/audio): voiced groups during speech with the F0 an
// independent pitch estimate finds, and (almost) none in the pauses.
//
// The defaults were tuned on the first 20 s of each voice (prompts in name order from the first
// file); these tests use other prompts (from file 150 on) so that they judge, not recite.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../spectrum/test_signals.hpp"
#include "front_end.hpp"
#include "sigtrack/sim/voice.hpp"
#include "speech_reference.hpp"

namespace sigtrack::audition {
namespace {

constexpr const char* kAllison = "/usr/share/asterisk/sounds/en_US_f_Allison";
constexpr const char* kCarlo = "/usr/share/asterisk/sounds/it_IT_m_Carlo";
constexpr std::size_t kFirstTestFile = 150;
constexpr double kSeconds = 20.0;

struct SpeechScore {
  int speech_frames = 0;    // within 20 dB of the loud (95th percentile) frames
  int speech_voiced = 0;    // ... with a voiced update
  int periodic_frames = 0;  // speech frames the reference finds periodic (> 0.8)
  int periodic_voiced = 0;
  int pause_frames = 0;  // 45 dB or more below the loud frames: silence and our noise
  int pause_voiced = 0;
  int compared = 0;  // voiced frames where the reference is periodic
  int agree = 0;     // ... whose strongest voiced group is within 5 % of its F0
  int voiced_updates = 0;
  int plausible = 0;  // voiced updates with F0 in 80-400 Hz
};

SpeechScore score_voice(const char* dir) {
  // Stereo: the right ear 12 samples (0.25 ms) late, white noise 30 dB under the speech.
  const std::vector<float> x = sim::load_voice(dir, kSeconds, kFirstTestFile);
  const auto reference = test::reference_frames(x, 4096, 1440);
  const double loud = test::energy_percentile(reference, 0.95);
  double speech_power = 0.0;
  int speech_count = 0;
  for (const auto& r : reference) {
    if (r.energy > 0.01 * loud) {
      speech_power += r.energy;
      ++speech_count;
    }
  }
  test::Stereo s(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.left[i] = x[i];
    s.right[i] = i >= 12 ? x[i - 12] : 0.0;
  }
  test::add_white_noise(s, std::sqrt(speech_power / speech_count) * std::pow(10.0, -30.0 / 20.0),
                        51);
  const test::FrontEnd fe;
  const auto run = fe.run(s.interleaved(), 960);

  SpeechScore score;
  for (std::size_t m = 0; m < run.updates.size() && m < reference.size(); ++m) {
    const test::ReferenceFrame& r = reference[m];
    const F0TrackUpdate* strongest = nullptr;
    for (const F0TrackUpdate& u : run.updates[m]) {
      if (!u.voiced) continue;
      ++score.voiced_updates;
      if (u.group.f0_hz >= 80.0 && u.group.f0_hz <= 400.0) ++score.plausible;
      if (strongest == nullptr || u.group.power > strongest->group.power) strongest = &u;
    }
    const bool speech = r.energy > 0.01 * loud;
    const bool pause = r.energy < loud * std::pow(10.0, -4.5);
    const bool periodic = r.periodicity > 0.8;
    score.speech_frames += speech ? 1 : 0;
    score.speech_voiced += speech && strongest != nullptr ? 1 : 0;
    score.periodic_frames += speech && periodic ? 1 : 0;
    score.periodic_voiced += speech && periodic && strongest != nullptr ? 1 : 0;
    score.pause_frames += pause ? 1 : 0;
    score.pause_voiced += pause && strongest != nullptr ? 1 : 0;
    if (strongest != nullptr && periodic) {
      ++score.compared;
      if (std::abs(strongest->group.f0_hz / r.f0_hz - 1.0) < 0.05) ++score.agree;
    }
  }
  return score;
}

void expect_speech_like(const SpeechScore& s, const std::string& voice) {
  SCOPED_TRACE(voice);
  ASSERT_GT(s.speech_frames, 300);  // 20 s of prompts: mostly speech
  ASSERT_GT(s.pause_frames, 10);    // and some silence between them
  // During speech: a voiced group in at least 40 % of the speech frames and 50 % of those the
  // reference finds periodic (tuning set, Allison / Carlo: 65 % / 44 %, periodic 68 % / 57 %).
  // Unvoiced consonants, onsets, fast glides and the 3-frame continuity gate take the rest.
  EXPECT_GE(s.speech_voiced, 0.40 * s.speech_frames)
      << s.speech_voiced << " of " << s.speech_frames;
  EXPECT_GE(s.periodic_voiced, 0.50 * s.periodic_frames)
      << s.periodic_voiced << " of " << s.periodic_frames;
  // In the pauses: at most 2 % of the frames (tuning set: none).
  EXPECT_LE(s.pause_voiced, 0.02 * s.pause_frames) << s.pause_voiced << " of " << s.pause_frames;
  // F0: the strongest voiced group within 5 % of the autocorrelation pitch in >= 75 % of the
  // frames where both have one (tuning set: 91 % / 81 %; the rest are octave confusions of
  // either method and glides within the 85 ms window).
  EXPECT_GE(s.agree, 0.75 * s.compared) << s.agree << " of " << s.compared;
  // Plausible F0 (80-400 Hz) for every voiced update: the grouping's range, so a check that the
  // config is in force rather than a measurement.
  EXPECT_EQ(s.plausible, s.voiced_updates);
}

bool have_voices() {
  return std::filesystem::is_directory(kAllison) && std::filesystem::is_directory(kCarlo);
}

TEST(Speech, AnEnglishFemaleVoiceGivesVoicedGroupsDuringSpeechOnly) {
  ASSERT_TRUE(have_voices()) << "needs the Debian packages asterisk-core-sounds-en-wav and "
                                "asterisk-core-sounds-it-wav (scripts/setup.sh)";
  expect_speech_like(score_voice(kAllison), "en_US_f_Allison");
}

TEST(Speech, AnItalianMaleVoiceGivesVoicedGroupsDuringSpeechOnly) {
  ASSERT_TRUE(have_voices()) << "needs the Debian packages asterisk-core-sounds-en-wav and "
                                "asterisk-core-sounds-it-wav (scripts/setup.sh)";
  expect_speech_like(score_voice(kCarlo), "it_IT_m_Carlo");
}

}  // namespace
}  // namespace sigtrack::audition

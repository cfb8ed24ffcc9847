// Silence and steady noise alone (issue 4, "Accuracy"): no more than 1 false event per 10 s,
// end to end through the real sig-sound. With nobody talking, every sound event is false.
//
//   silence       only the converters' noise (-100 dBFS per ear)
//   room noise    a fan: broadband noise rendered from 45 deg through a room of RT60 0.2 s, plus
//                 diffuse noise, 10 dB under a talker at 1 m (the noise of the 10 dB SNR scenes)
//   hum           the same room noise plus a steady 100 Hz hum with harmonics from -30 deg (a
//                 transformer or a fan's blade rate): harmonic, but steady, so the room's floor
//                 must learn it rather than report a talker
// 20 s of each (two issue-sized 10 s windows), rendered with KEMAR and localized with the sphere
// model (crossed, though with no talker the head model hardly matters), next to GCC-PHAT.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sigtrack/sim/binaural.hpp"
#include "sound_scenes.hpp"

namespace sigtrack::audition::apptest {
namespace {

constexpr const char* kTag = "sound-false";
constexpr double kSeconds = 20.0;
// Levels against the talkers of the other tests (kSpeechRmsAt1m, about -55 dBFS at 1 m):
constexpr double kSelfNoiseRms = 1e-5;                 // -100 dBFS: 16-bit converter's floor
constexpr double kFanRms = kSpeechRmsAt1m / 3.1623;    // -10 dB: the 10 dB SNR scenes' noise
constexpr double kDiffuseRms = kSpeechRmsAt1m / 10.0;  // -20 dB

// A mono source rendered through the room from `azimuth_deg` and added to the scene's ears.
void add_room_source(Scene& scene, const std::vector<float>& mono, double azimuth_deg,
                     std::uint64_t seed) {
  sim::RenderOptions ro;
  sim::ShoeboxRoom room;
  room.rt60_s = 0.2;
  ro.room = room;
  ro.seed = seed;
  const auto ears = sim::render_source(
      mono,
      [azimuth_deg](double) {
        return sim::SourceState{azimuth_deg, 0.0, 1.0};
      },
      hrirs(scene.spec.head), ro);
  for (std::size_t i = 0; i < scene.left.size(); ++i) {
    scene.left[i] += ears.left[i];
    scene.right[i] += ears.right[i];
  }
}

Scene room_noise_scene(bool with_hum) {
  Scene s = empty_scene(kSeconds, Head::kKemar);
  std::mt19937_64 rng(5);
  std::normal_distribution<float> g(0.0F, static_cast<float>(kFanRms));
  std::vector<float> fan(s.left.size());
  for (auto& v : fan) v = g(rng);
  add_room_source(s, fan, 45.0, 6);
  if (with_hum) {
    // 100 Hz and its first 9 harmonics falling as 1/n, RMS about kFanRms.
    std::vector<float> hum(s.left.size());
    for (std::size_t i = 0; i < hum.size(); ++i) {
      double v = 0.0;
      for (int n = 1; n <= 10; ++n)
        v += std::sin(2.0 * std::numbers::pi * 100.0 * n * static_cast<double>(i) / kFs) / n;
      hum[i] = static_cast<float>(kFanRms * v);
    }
    add_room_source(s, hum, -30.0, 7);
  }
  // The diffuse part: independent noise in each ear.
  sim::StereoSignal ears;
  ears.left = std::move(s.left);
  ears.right = std::move(s.right);
  sim::add_background_noise(ears, kDiffuseRms, 8);
  s.left = std::move(ears.left);
  s.right = std::move(ears.right);
  return s;
}

struct Measured {
  std::size_t paper_events = 0, baseline_events = 0;
};

// `case_name`: silence | room_noise | hum.
const Measured& measure(const std::string& case_name) {
  static std::map<std::string, Measured> cache;
  if (auto it = cache.find(case_name); it != cache.end()) return it->second;
  const auto wav = work_dir(kTag) / (case_name + ".wav");
  if (case_name == "silence") {
    write_scene_wav(empty_scene(kSeconds), wav, {.noise_rms = kSelfNoiseRms});
  } else {
    write_scene_wav(room_noise_scene(case_name == "hum"), wav, {.noise_rms = kSelfNoiseRms});
  }
  const Localizer paper{"paper", crossed_head_model(Head::kKemar)};
  const Localizer gcc{"gcc_phat", crossed_head_model(Head::kKemar)};
  const auto runs = run_sig_sound_all(
      {{wav, case_name + "-paper", paper.args()}, {wav, case_name + "-gcc", gcc.args()}},
      work_dir(kTag));
  for (const auto& r : runs) {
    if (r.exit_code != 0) ADD_FAILURE() << "sig-sound failed on " << case_name << ":\n" << r.err;
  }
  Measured m{runs[0].events.size(), runs[1].events.size()};
  std::printf("%-10s %.0f s, no talker: %zu events (%s), %zu events (%s)\n", case_name.c_str(),
              kSeconds, m.paper_events, paper.name().c_str(), m.baseline_events,
              gcc.name().c_str());
  for (const auto& e : runs[0].events) {
    std::printf("    false event at %.2f s: azimuth %+.0f deg, F0 %.0f Hz, %.1f dB\n", e.capture_s,
                e.azimuth_deg, e.f0_hz, e.power_db);
  }
  std::fflush(stdout);
  ::testing::Test::RecordProperty(case_name + "-paper-events", std::to_string(m.paper_events));
  return cache.emplace(case_name, m).first->second;
}

// Issue 4: "no more than 1 false event per 10 s": 2 in 20 s.
constexpr std::size_t kAllowed = static_cast<std::size_t>(kSeconds / 10.0);

TEST(NoTalker, SilenceGivesAtMostOneFalseEventPer10Seconds) {
  EXPECT_LE(measure("silence").paper_events, kAllowed);
}

TEST(NoTalker, SteadyRoomNoiseGivesAtMostOneFalseEventPer10Seconds) {
  EXPECT_LE(measure("room_noise").paper_events, kAllowed);
}

TEST(NoTalker, SteadyHarmonicHumGivesAtMostOneFalseEventPer10Seconds) {
  EXPECT_LE(measure("hum").paper_events, kAllowed);
}

}  // namespace
}  // namespace sigtrack::audition::apptest

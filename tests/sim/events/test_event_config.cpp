// The event level's settings from YAML: config/sim-events.yaml holds the struct defaults, a
// scene's `events:` section overrides them key by key, mistakes name file, line and key, and a
// setting changes the events the way it says (miss rate 1: none; σ 0: exactly the truth).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "../../support/temp_dir.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/events.hpp"

namespace sigtrack::sim {
namespace {

using sigtrack::testing::TempDir;

// Alice 2 m ahead at exactly 20° (a point of the 5° candidate grid), talking all the time; the
// camera sees her. {EVENTS} is replaced by each test's section.
constexpr std::string_view kScene = R"(duration_s: 5
seed: 3
room: {size_m: [8, 8, 3], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [2.0, 4.0]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics:
    left_ear: [0, 0.09, 0]
    right_ear: [0, -0.09, 0]
    inner_left: [-0.05, 0.04, -0.02]
    inner_right: [-0.05, -0.04, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
  - name: alice
    face_images: [face.pgm]
    voice: [voice.wav]
    face_width_m: 0.16
    f0_hz: 210
    trajectory: [{t_s: 0, x_m: 3.879385, y_m: 4.684040}]
    speaking: [{start_s: 0, end_s: 5}]
{EVENTS})";

std::string scene_with(std::string_view events) {
  std::string s(kScene);
  s.replace(s.find("{EVENTS}"), 8, events);
  return s;
}

int line_of(std::string_view text, std::string_view needle) {
  const auto at = text.find(needle);
  if (at == std::string_view::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

template <class F>
config::ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return config::ConfigError("", 0, 0, "", "");
}

std::filesystem::path source_dir() {
  const char* env = std::getenv("SIGTRACK_SOURCE_DIR");
  return env != nullptr ? std::filesystem::path(env)
                        : std::filesystem::path(SIGTRACK_TEST_SOURCE_DIR);
}

class EventConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("face.pgm", "stand-in");  // the event level reads no media
    dir_.write("voice.wav", "stand-in");
  }
  std::filesystem::path write(const std::string& text) { return dir_.write("scene.yaml", text); }
  Scene load(const std::string& text, const SceneOptions& o = {}) {
    return load_scene(write(text), o);
  }

  // Loads `text`, expects an error at the line holding `marker` with `key`.
  void expect_error(const std::string& text, std::string_view marker, const std::string& key) {
    const auto path = write(text);
    const auto e = error_of([&] { load_scene(path); });
    EXPECT_EQ(e.file(), path.string()) << e.what();
    EXPECT_EQ(e.line(), line_of(text, marker)) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }

  TempDir dir_{"sim-event-config"};
};

TEST_F(EventConfig, ShippedFileHoldsTheStructDefaults) {
  const auto path = source_dir() / "config/sim-events.yaml";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  // Read over settings that differ everywhere from the defaults, so that a key missing from the
  // file (left at the base value) shows up as a difference.
  EventNoise base;
  base.sound.cycle_ms = base.face.cycle_ms = base.speaker.cycle_ms = 1.0;
  base.sound.azimuth_sigma_deg = 77.0;
  const EventNoise shipped = load_event_noise_file(path, base);
  EXPECT_TRUE(shipped == EventNoise{}) << "config/sim-events.yaml and event_noise.hpp disagree";
  // The default file resolves there when $SIGTRACK_CONFIG_DIR is not set.
  if (std::getenv("SIGTRACK_CONFIG_DIR") == nullptr) {
    EXPECT_EQ(std::filesystem::weakly_canonical(default_event_noise_file()),
              std::filesystem::weakly_canonical(path));
  }
}

TEST_F(EventConfig, SceneSectionOverridesTheDefaultsKeyByKey) {
  SceneOptions o;
  o.event_defaults.sound.miss_probability = 0.3;  // as if read from a defaults file
  o.event_defaults.face.p_correct = 0.7;
  const Scene s = load(scene_with("events:\n  sound: {azimuth_sigma_deg: 2.5}\n"
                                  "  motor: {enabled: false}\n"
                                  "  extra_enrolled_names: [zed]\n"),
                       o);
  EXPECT_EQ(s.events.sound.azimuth_sigma_deg, 2.5);  // the scene's
  EXPECT_EQ(s.events.sound.miss_probability, 0.3);   // the defaults', not overridden
  EXPECT_EQ(s.events.face.p_correct, 0.7);
  EXPECT_FALSE(s.events.motor.enabled);
  EXPECT_EQ(s.events.extra_enrolled_names, std::vector<std::string>{"zed"});
  EXPECT_EQ(s.events.stereo, StereoNoise{});  // untouched sections keep the struct defaults
  // No section: the defaults as given.
  EXPECT_TRUE(load(scene_with(""), o).events == o.event_defaults);
}

TEST_F(EventConfig, UnknownKeyIsReportedWithItsLine) {
  const auto text = scene_with("events:\n  sound:\n    miss_probabilty: 0.2\n");
  expect_error(text, "miss_probabilty", "events.sound.miss_probabilty");
}

TEST_F(EventConfig, UnknownSectionIsReported) {
  const auto text = scene_with("events:\n  lidar: {enabled: true}\n");
  expect_error(text, "lidar", "events.lidar");
}

TEST_F(EventConfig, ProbabilityOutsideZeroToOne) {
  const auto text = scene_with("events:\n  face: {miss_probability: 1.5}\n");
  expect_error(text, "miss_probability: 1.5", "events.face.miss_probability");
}

TEST_F(EventConfig, WrongType) {
  const auto text = scene_with("events:\n  stereo:\n    cycle_ms: fast\n");
  expect_error(text, "cycle_ms: fast", "events.stereo.cycle_ms");
}

TEST_F(EventConfig, ZeroCycleAndNegativeSigma) {
  expect_error(scene_with("events:\n  speaker: {cycle_ms: 0}\n"), "cycle_ms: 0",
               "events.speaker.cycle_ms");
  expect_error(scene_with("events:\n  sound: {azimuth_sigma_deg: -1}\n"), "azimuth_sigma_deg",
               "events.sound.azimuth_sigma_deg");
}

TEST_F(EventConfig, FalseAlarmF0RangeMustBeOrdered) {
  const auto text = scene_with(
      "events:\n  sound:\n    false_alarm_f0_min_hz: 250\n    false_alarm_f0_max_hz: 120\n");
  expect_error(text, "false_alarm_f0_max_hz", "events.sound.false_alarm_f0_max_hz");
}

TEST_F(EventConfig, SettingsFileErrorsNameThatFile) {
  const std::string text = "events:\n  motor:\n    yaw_sigma_degg: 1\n";
  const auto path = dir_.write("my-events.yaml", text);
  const auto e = error_of([&] { load_event_noise_file(path); });
  EXPECT_EQ(e.file(), path.string()) << e.what();
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_EQ(e.key(), "events.motor.yaw_sigma_degg") << e.what();
  // A file without the section is an error too (not silently the defaults).
  const auto empty = dir_.write("empty.yaml", "sound: {}\n");
  EXPECT_THROW(load_event_noise_file(empty), config::ConfigError);
}

template <class T>
std::size_t count_of(const std::vector<SimEvent>& events) {
  std::size_t n = 0;
  for (const auto& e : events) n += std::holds_alternative<T>(e.message) ? 1 : 0;
  return n;
}

TEST_F(EventConfig, MissRateOneMeansNoEventsOfThatKind) {
  // Baseline with the defaults: Alice is heard and seen.
  const Scene plain = load(scene_with(""));
  const auto before = simulate_events(plain, compute_truth(plain));
  ASSERT_GT(count_of<v1::SoundEvent>(before), 100u);

  const Scene s =
      load(scene_with("events:\n  sound: {miss_probability: 1, false_alarm_per_s: 0}\n"
                      "  speaker: {miss_probability: 1}\n"
                      "  face: {miss_probability: 1}\n"));
  const auto events = simulate_events(s, compute_truth(s));
  EXPECT_EQ(count_of<v1::SoundEvent>(events), 0u);
  EXPECT_EQ(count_of<v1::SpeakerEvent>(events), 0u);
  // The face node still sends its frames (one a cycle), all without faces.
  std::size_t frames = 0;
  for (const auto& e : events) {
    if (const auto* f = std::get_if<v1::FaceFrame>(&e.message)) {
      ++frames;
      EXPECT_EQ(f->faces_size(), 0);
    }
  }
  EXPECT_GT(frames, 0u);
  // The stereo node, not named, keeps finding Alice's body.
  std::size_t bodies = 0;
  for (const auto& e : events)
    if (const auto* f = std::get_if<v1::StereoFrame>(&e.message)) bodies += f->objects_size();
  EXPECT_GT(bodies, 50u);
}

TEST_F(EventConfig, DisabledNodeSendsNothing) {
  const Scene s =
      load(scene_with("events:\n  stereo: {enabled: false}\n  motor: {enabled: false}\n"));
  const auto events = simulate_events(s, compute_truth(s));
  EXPECT_EQ(count_of<v1::StereoFrame>(events), 0u);
  EXPECT_EQ(count_of<v1::MotorState>(events), 0u);
  EXPECT_GT(count_of<v1::FaceFrame>(events), 0u);
}

TEST_F(EventConfig, ZeroNoiseGivesEventsExactlyOnTheTruth) {
  const Scene s = load(scene_with(R"(events:
  sound: {azimuth_sigma_deg: 0, f0_jitter_rel: 0, miss_probability: 0, false_alarm_per_s: 0,
          split_group_probability: 0}
  face: {azimuth_sigma_deg: 0, elevation_sigma_deg: 0, distance_rel_sigma: 0, miss_probability: 0}
  stereo: {azimuth_sigma_deg: 0, elevation_sigma_deg: 0, distance_rel_sigma: 0, miss_probability: 0}
)"));
  const auto truth = compute_truth(s);
  // Hand-computed truth: (3.879385, 4.684040) from (2, 4) is 2 m at 20°; head 1.6 m against the
  // camera's 1.2 m is atan(0.4 / 2).
  ASSERT_NEAR(truth[0].people[0].body_azimuth_deg, 20.0, 1e-4);
  ASSERT_NEAR(truth[0].people[0].distance_m, 2.0, 1e-5);
  const double elevation_deg = geometry::rad_to_deg(std::atan(0.4 / 2.0));
  const auto events = simulate_events(s, truth);
  // 5 s at 30 ms: captures at 0, 30, ..., 4980 ms, one event each (no misses, no false alarms).
  EXPECT_EQ(count_of<v1::SoundEvent>(events), 167u);
  std::size_t faces = 0, bodies = 0;
  for (const auto& e : events) {
    if (const auto* m = std::get_if<v1::SoundEvent>(&e.message)) {
      EXPECT_EQ(m->candidates(0).azimuth_deg(), 20.0);  // on the grid: the truth, rounded to none
      EXPECT_EQ(m->f0_hz(), 210.0);
    } else if (const auto* f = std::get_if<v1::FaceFrame>(&e.message)) {
      ASSERT_EQ(f->faces_size(), 1);
      ++faces;
      // Tolerance: the truth's own rounding of the hand-written position (5e-4°, 1e-5 m).
      EXPECT_NEAR(f->faces(0).azimuth_deg(), 20.0, 1e-3);
      EXPECT_NEAR(f->faces(0).distance_m(), 2.0, 1e-5);
      EXPECT_NEAR(f->faces(0).elevation_deg(), elevation_deg, 1e-3);
    } else if (const auto* st = std::get_if<v1::StereoFrame>(&e.message)) {
      ASSERT_EQ(st->objects_size(), 1);
      ++bodies;
      EXPECT_NEAR(st->objects(0).azimuth_deg(), 20.0, 1e-3);
      EXPECT_NEAR(st->objects(0).distance_m(), 2.0, 1e-5);
    }
  }
  EXPECT_EQ(faces, 34u);    // 0, 150, ..., 4950 ms
  EXPECT_EQ(bodies, 101u);  // 0, 50, ..., 5000 ms
}

}  // namespace
}  // namespace sigtrack::sim

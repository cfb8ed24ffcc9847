// Event level of the simulator: statistics of the drawn events against the truth they came from
// (noise, misses, false alarms, identities), the visibility rules, stamping, the body frame,
// determinism and the event log.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/events.hpp"

namespace sigtrack::sim {
namespace {

using sigtrack::testing::TempDir;

// Room 8 × 8 m, the robot at (2, 4) looking along +x, camera 60° wide; {PEOPLE}, {YAW} and
// {OCCLUDERS} are filled in per test.
constexpr std::string_view kSceneHead = R"(duration_s: 20
seed: 11
room: {size_m: [8, 8, 3], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [2.0, 4.0]
  head_height_m: 1.2
  yaw_limits_deg: [-180, 180]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics:
    left_ear: [0, 0.09, 0]
    right_ear: [0, -0.09, 0]
    inner_left: [-0.05, 0.04, -0.02]
    inner_right: [-0.05, -0.04, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
)";

// One person block; `trajectory`, `speaking` and `looking_away` are YAML flow lists.
std::string person(const std::string& name, double f0_hz, const std::string& trajectory,
                   const std::string& speaking, const std::string& looking_away = "[]") {
  return "  - name: " + name + "\n    face_images: [face.pgm]\n    voice: [voice.wav]\n" +
         "    face_width_m: 0.16\n    f0_hz: " + std::to_string(f0_hz) +
         "\n    trajectory: " + trajectory + "\n    speaking: " + speaking +
         "\n    looking_away: " + looking_away + "\n    arm_out: []\n";
}

class Events : public ::testing::Test {
 protected:
  Scene load(const std::string& people, const std::string& body_yaw = "[]",
             const std::string& occluders = "[]") {
    // The scene loader insists the media exist; their content is not read at the event level.
    dir_.write("face.pgm", "stand-in");
    dir_.write("voice.wav", "stand-in");
    const std::string text = std::string(kSceneHead) + "people:\n" + people +
                             "body_yaw: " + body_yaw + "\noccluders: " + occluders + "\n";
    return load_scene(dir_.write("scene.yaml", text));
  }
  TempDir dir_{"sim-events"};
};

template <class T>
std::vector<const T*> of_type(const std::vector<SimEvent>& events) {
  std::vector<const T*> out;
  for (const auto& e : events)
    if (const T* m = std::get_if<T>(&e.message)) out.push_back(m);
  return out;
}
// The pointers point into `events`: a temporary would leave them dangling.
template <class T>
std::vector<const T*> of_type(const std::vector<SimEvent>&& events) = delete;

const TruthFrame& truth_at_ns(const std::vector<TruthFrame>& truth, clock::Nanos t_ns) {
  // Truth every 10 ms and every cycle a multiple of 10 ms: the frame index is exact.
  const auto i = static_cast<std::size_t>(std::llround(static_cast<double>(t_ns) * 1e-7));
  return truth.at(i);
}

struct Stats {
  double mean = 0.0;
  double sd = 0.0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return s;
}

// Alice 2 m away at 20° to the left (y = 4 + 2·tan 20°), speaking all the time; Bob silent.
const std::string kAliceAt20 =
    person("alice", 210, "[{t_s: 0, x_m: 4.0, y_m: 4.72794}]", "[{start_s: 0, end_s: 20}]") +
    person("bob", 120, "[{t_s: 0, x_m: 4.0, y_m: 2.0}]", "[]");

TEST_F(Events, SoundAzimuthErrorMissAndF0MatchTheConfiguration) {
  const Scene s = load(kAliceAt20);
  const auto truth = compute_truth(s);
  EventNoise noise;
  noise.sound.false_alarm_per_s = 0.0;      // every event is Alice's
  noise.sound.split_group_probability = 0;  // one group per voice (split groups: test below)
  const auto sounds_events = simulate_events(s, truth, noise, 1);
  const auto sounds = of_type<v1::SoundEvent>(sounds_events);
  const double cycles = std::floor(20.0 / 0.030) + 1;  // captures at 0, 30 ms, ... ≤ 20 s
  std::vector<double> errors;
  for (const auto* e : sounds) {
    const PersonTruth& alice = truth_at_ns(truth, e->header().capture_time_ns()).people[0];
    ASSERT_EQ(e->candidates_size(), 20);
    errors.push_back(e->candidates(0).azimuth_deg() - alice.body_azimuth_deg);
    // Per-speaker F0: 210 Hz with 1 % jitter; 5 % is five σ.
    EXPECT_NEAR(e->f0_hz(), 210.0, 0.05 * 210.0);
    ASSERT_GE(e->peaks_size(), 10);  // 210 … 2520 Hz are all in the 90 Hz – 3 kHz band
    for (const auto& p : e->peaks())
      EXPECT_NEAR(p.frequency_hz(), p.harmonic_number() * e->f0_hz(), 1e-9);
    for (const auto& c : e->candidates()) {
      EXPECT_LE(std::abs(c.azimuth_deg()), 90.0);
      EXPECT_NEAR(std::remainder(c.azimuth_deg(), 5.0), 0.0, 1e-9);  // the 5° grid
    }
    for (int k = 1; k < e->candidates_size(); ++k)
      EXPECT_LE(e->candidates(k).belief(), e->candidates(k - 1).belief());
  }
  // Misses 10 %: binomial σ over ~667 cycles is 1.2 %; 4 % is over three σ.
  EXPECT_NEAR(static_cast<double>(sounds.size()) / cycles, 0.9, 0.04);
  // The best candidate is the noisy direction rounded to the 5° grid, which adds 5²/12 to the
  // variance. Mean: standard error ≈ 5.2/√600 ≈ 0.2°, allow 0.8°. σ within 20 % (the issue's).
  const Stats st = stats(errors);
  EXPECT_NEAR(st.mean, 0.0, 0.8);
  const double expected_sd = std::sqrt(5.0 * 5.0 + 25.0 / 12.0);
  EXPECT_NEAR(st.sd, expected_sd, 0.2 * expected_sd);
}

// Split groups (sig-sound splitting a real voice): about split_group_probability of the voice's
// groups come with a second group of the same capture, at the voice's direction (within 4 σ of
// the truth: σ = 5°), its F0 of no harmonic relation to the voice's (ratio 0.6..1.8, not within
// 10 % of 1:1), split_power_drop_db weaker.
TEST_F(Events, SplitGroupsComeWithTheVoiceAtItsDirection) {
  const Scene s = load(kAliceAt20);
  const auto truth = compute_truth(s);
  EventNoise noise;
  noise.sound.false_alarm_per_s = 0.0;
  noise.sound.miss_probability = 0.0;
  noise.sound.split_group_probability = 0.4;
  const auto events = simulate_events(s, truth, noise, 3);
  const auto sounds = of_type<v1::SoundEvent>(events);
  std::map<std::int64_t, std::vector<const v1::SoundEvent*>> by_capture;
  for (const auto* e : sounds) by_capture[e->header().capture_time_ns()].push_back(e);
  std::size_t split = 0;
  for (const auto& [t, groups] : by_capture) {
    ASSERT_LE(groups.size(), 2U);
    if (groups.size() < 2) continue;
    ++split;
    const PersonTruth& alice = truth_at_ns(truth, t).people[0];
    const double ratio = groups[1]->f0_hz() / groups[0]->f0_hz();
    EXPECT_TRUE(ratio >= 0.55 && ratio <= 1.85 && std::abs(ratio - 1.0) >= 0.09) << ratio;
    EXPECT_NEAR(groups[1]->candidates(0).azimuth_deg(), alice.body_azimuth_deg, 20.0);
    EXPECT_NEAR(groups[0]->power_db() - groups[1]->power_db(), 6.0, 1e-9);
  }
  // Binomial over ~667 captures: σ of the share ≈ 0.019; 0.06 is three σ.
  EXPECT_NEAR(static_cast<double>(split) / static_cast<double>(by_capture.size()), 0.4, 0.06);
}

TEST_F(Events, ConfiguredSigmaIsWhatTheEventsShow) {
  const Scene s = load(kAliceAt20);
  const auto truth = compute_truth(s);
  EventNoise noise;
  noise.sound.false_alarm_per_s = 0.0;
  noise.sound.split_group_probability = 0;
  noise.sound.azimuth_sigma_deg = 10.0;
  noise.sound.miss_probability = 0.3;
  std::vector<double> errors;
  const auto sounds_events = simulate_events(s, truth, noise, 2);
  const auto sounds = of_type<v1::SoundEvent>(sounds_events);
  for (const auto* e : sounds)
    errors.push_back(e->candidates(0).azimuth_deg() -
                     truth_at_ns(truth, e->header().capture_time_ns()).people[0].body_azimuth_deg);
  const double expected_sd = std::sqrt(100.0 + 25.0 / 12.0);
  EXPECT_NEAR(stats(errors).sd, expected_sd, 0.2 * expected_sd);
  // Binomial σ of the 30 % miss rate over 667 cycles ≈ 1.8 %; allow 7 % (four σ).
  EXPECT_NEAR(1.0 - static_cast<double>(sounds.size()) / 667.0, 0.3, 0.07);
}

TEST_F(Events, FalseAlarmRateAndSpreadInASilentRoom) {
  const Scene s = load(person("alice", 210, "[{t_s: 0, x_m: 4.0, y_m: 4.0}]", "[]"));
  const auto truth = compute_truth(s);
  EventNoise noise;
  noise.sound.false_alarm_per_s = 5.0;
  const auto sounds_events = simulate_events(s, truth, noise, 3);
  const auto sounds = of_type<v1::SoundEvent>(sounds_events);
  // Poisson with mean 5/s × 20 s = 100: σ = 10, allow three σ.
  EXPECT_NEAR(static_cast<double>(sounds.size()), 100.0, 30.0);
  std::vector<double> az;
  for (const auto* e : sounds) {
    az.push_back(e->candidates(0).azimuth_deg());
    EXPECT_GE(e->f0_hz(), 100.0);
    EXPECT_LE(e->f0_hz(), 300.0);
  }
  // Uniform in ±90°: σ = 52°, the mean's standard error ≈ 5°; allow 20°. Spread: σ ≈ 52° ± 20 %.
  const Stats st = stats(az);
  EXPECT_NEAR(st.mean, 0.0, 20.0);
  EXPECT_NEAR(st.sd, 180.0 / std::sqrt(12.0), 0.2 * 180.0 / std::sqrt(12.0));
}

TEST_F(Events, SourceBehindFoldsToItsFrontImage) {
  // Alice at body azimuth 150° (behind, to the left): a two-microphone array hears 30°.
  const double y = 4.0 + 1.5 * std::tan(geometry::deg_to_rad(30.0));
  const Scene s = load(person("alice", 210, "[{t_s: 0, x_m: 0.5, y_m: " + std::to_string(y) + "}]",
                              "[{start_s: 0, end_s: 20}]"));
  const auto truth = compute_truth(s);
  ASSERT_NEAR(truth[0].people[0].body_azimuth_deg, 150.0, 1e-3);
  EventNoise noise;
  noise.sound.azimuth_sigma_deg = 0.0;
  noise.sound.false_alarm_per_s = 0.0;
  const auto sounds_events = simulate_events(s, truth, noise, 4);
  const auto sounds = of_type<v1::SoundEvent>(sounds_events);
  ASSERT_FALSE(sounds.empty());
  for (const auto* e : sounds) EXPECT_NEAR(e->candidates(0).azimuth_deg(), 30.0, 1e-9);
}

TEST_F(Events, TurningTheBodyShiftsEverySoundEventByMinusTheTurn) {
  // Alice at world azimuth 40°; the body held at 0° in one scene and at 30° in the other.
  const std::string alice = person(
      "alice", 210,
      "[{t_s: 0, x_m: 4.0, y_m: " + std::to_string(4.0 + 2.0 * std::tan(0.698131700797)) + "}]",
      "[{start_s: 0, end_s: 20}]");
  const Scene straight = load(alice, "[{t_s: 0, yaw_deg: 0}]");
  const Scene turned = load(alice, "[{t_s: 0, yaw_deg: 30}]");
  EventNoise noise;
  noise.sound.false_alarm_per_s = 0.0;
  const auto a_events = simulate_events(straight, compute_truth(straight), noise, 5);
  const auto a = of_type<v1::SoundEvent>(a_events);
  const auto b_events = simulate_events(turned, compute_truth(turned), noise, 5);
  const auto b = of_type<v1::SoundEvent>(b_events);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 500u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]->header().capture_time_ns(), b[i]->header().capture_time_ns());
    // The same noise draw, the body turned by a multiple of the 5° grid: an exact shift.
    EXPECT_NEAR(b[i]->candidates(0).azimuth_deg() - a[i]->candidates(0).azimuth_deg(), -30.0, 1e-9);
  }
}

TEST_F(Events, FacesOnlyWhenVisibleWithNoisyDistanceAndMostlyTheRightName) {
  // Alice straight ahead 2 m away, looks away in [5, 8), walks out of view (to y = 7.5, 60° left)
  // over [12, 16) and stays there.
  const Scene s = load(person("alice", 210,
                              "[{t_s: 0, x_m: 4.0, y_m: 4.0}, {t_s: 12, x_m: 4.0, y_m: 4.0}, "
                              "{t_s: 16, x_m: 4.0, y_m: 7.5}]",
                              "[]", "[{start_s: 5, end_s: 8}]"));
  const auto truth = compute_truth(s);
  EventNoise noise;
  noise.face.cycle_ms = 50.0;  // three times the paper's rate, for tighter statistics
  const auto events = simulate_events(s, truth, noise, 6);
  const auto frames = of_type<v1::FaceFrame>(events);
  EXPECT_EQ(frames.size(), 401u);  // one a cycle: 0, 50 ms, … 20 s
  const auto camera = s.robot.camera.model();
  int visible = 0, seen = 0, correct = 0;
  std::vector<double> rel_err;
  for (const auto* f : frames) {
    const PersonTruth& alice = truth_at_ns(truth, f->header().capture_time_ns()).people[0];
    if (!alice.face_visible) {
      EXPECT_EQ(f->faces_size(), 0) << "at " << f->header().capture_time_ns() << " ns";
      continue;
    }
    ++visible;
    ASSERT_LE(f->faces_size(), 1);
    if (f->faces_size() == 0) continue;
    ++seen;
    const v1::Face& face = f->faces(0);
    ASSERT_EQ(face.ids_size(), 5);  // alice + four other enrolled names
    if (face.ids(0).name() == "alice") ++correct;
    rel_err.push_back(face.distance_m() / alice.distance_m - 1.0);
    EXPECT_NEAR(face.azimuth_deg(), alice.body_azimuth_deg, 5.0);  // five σ of 1°
    // The box is near the true projection: 1° of azimuth noise ≈ 10 px here; allow five σ.
    const double az = geometry::deg_to_rad(alice.body_azimuth_deg);
    const geometry::Point3 p{
        alice.distance_m * std::cos(az), alice.distance_m * std::sin(az),
        alice.distance_m * std::tan(geometry::deg_to_rad(alice.elevation_deg))};
    const auto px = camera.project(p);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(face.box().x_px() + face.box().width_px() / 2.0, px->u, 50.0);
    // And exactly where the camera model puts a face at the measured place (the face module
    // derives both from the box): centre and width f·w/Z to the box's whole-pixel rounding.
    const double maz = geometry::deg_to_rad(face.azimuth_deg());
    const geometry::Point3 m{
        face.distance_m() * std::cos(maz), face.distance_m() * std::sin(maz),
        face.distance_m() * std::tan(geometry::deg_to_rad(face.elevation_deg()))};
    const auto mpx = camera.project(m);
    ASSERT_TRUE(mpx.has_value());
    const bool clipped =
        face.box().x_px() == 0 || face.box().x_px() + face.box().width_px() == camera.width_px();
    if (!clipped) {  // a face half out of the image has a clipped box
      EXPECT_NEAR(face.box().x_px() + face.box().width_px() / 2.0, mpx->u, 1.0);
      EXPECT_NEAR(face.box().width_px(), camera.projected_size_px(0.16, m.x_m), 1.0);
    }
  }
  // Visible in [0, 5) and [8, ~13.3) (out of the 30° half-view past y = 4 + 2·tan 30°): ~205
  // frames; the look-away and the walk-out removed.
  EXPECT_GT(visible, 190);
  EXPECT_LT(visible, 220);
  // Miss 5 %: binomial σ ≈ 1.5 % over ~205 frames; allow 6 % (four σ).
  EXPECT_NEAR(static_cast<double>(seen) / visible, 0.95, 0.06);
  // p_correct 0.9: σ ≈ 2.1 %; allow 8 %.
  EXPECT_NEAR(static_cast<double>(correct) / seen, 0.9, 0.08);
  // Relative distance error: mean 0 (standard error ≈ 0.7 %, allow 3 %), σ 10 % within 20 %
  // (the σ estimate from ~195 samples has a standard error of ~0.5 %).
  const Stats st = stats(rel_err);
  EXPECT_NEAR(st.mean, 0.0, 0.03);
  EXPECT_NEAR(st.sd, 0.1, 0.02);
}

TEST_F(Events, StereoSeesBodiesInViewButNotBehindAnOccluder) {
  // Alice ahead looking away all the time (stereo still sees her); Bob at −20° behind a pole.
  const std::string people =
      person("alice", 210, "[{t_s: 0, x_m: 5.0, y_m: 4.0}]", "[]", "[{start_s: 0, end_s: 20}]") +
      person("bob", 120, "[{t_s: 0, x_m: 4.0, y_m: 3.27206}]", "[]");
  const Scene s =
      load(people, "[]", "[{kind: pole, center_m: [3.0, 3.636], radius_m: 0.1, height_m: 2.5}]");
  const auto truth = compute_truth(s);
  ASSERT_TRUE(truth[0].people[1].occluded);
  ASSERT_TRUE(truth[0].people[1].in_view);
  EventNoise noise;
  const auto events = simulate_events(s, truth, noise, 7);
  const auto faces = of_type<v1::FaceFrame>(events);
  EXPECT_TRUE(std::all_of(faces.begin(), faces.end(),
                          [](const v1::FaceFrame* f) { return f->faces_size() == 0; }));
  const auto frames = of_type<v1::StereoFrame>(events);
  std::vector<double> rel_err;
  const auto rig = s.robot.stereo_rig();
  for (const auto* f : frames) {
    ASSERT_LE(f->objects_size(), 1);  // only Alice
    for (const auto& o : f->objects()) {
      EXPECT_NEAR(o.azimuth_deg(), 0.0, 2.5);  // five σ of 0.5°
      rel_err.push_back(o.distance_m() / 3.0 - 1.0);
      EXPECT_NEAR(
          o.disparity_px(),
          rig.disparity_px(o.distance_m() * std::cos(geometry::deg_to_rad(o.azimuth_deg()))), 1e-9);
    }
  }
  ASSERT_GT(rel_err.size(), 350u);  // 401 frames, 2 % misses
  // Every distance within five σ of 3 %; the σ itself within 20 %.
  for (double e : rel_err) EXPECT_LT(std::abs(e), 0.15);
  EXPECT_NEAR(stats(rel_err).sd, 0.03, 0.2 * 0.03);
}

TEST_F(Events, SpeakerEventsOnlyForASingleSpeaker) {
  // Alice alone in [0, 6), both in [6, 10), Bob alone in [10, 20).
  const std::string people =
      person("alice", 210, "[{t_s: 0, x_m: 4.0, y_m: 4.0}]", "[{start_s: 0, end_s: 10}]") +
      person("bob", 120, "[{t_s: 0, x_m: 4.0, y_m: 2.0}]", "[{start_s: 6, end_s: 20}]");
  const Scene s = load(people);
  const auto truth = compute_truth(s);
  EventNoise noise;
  noise.speaker.cycle_ms = 50.0;  // four times the paper's rate, for tighter statistics
  const auto speakers_events = simulate_events(s, truth, noise, 8);
  const auto speakers = of_type<v1::SpeakerEvent>(speakers_events);
  int correct = 0;
  for (const auto* e : speakers) {
    const double start_s = static_cast<double>(e->span_start_time_ns()) * 1e-9;
    const double end_s = static_cast<double>(e->span_end_time_ns()) * 1e-9;
    EXPECT_NEAR(end_s - start_s, 0.05, 1e-9);
    EXPECT_EQ(e->span_end_time_ns(), e->header().capture_time_ns());
    // Nothing from a window that touches the simultaneous speech.
    EXPECT_TRUE(end_s < 6.0 + 1e-9 || start_s >= 10.0 - 1e-9) << start_s << " .. " << end_s;
    const std::string truth_name = end_s < 6.0 + 1e-9 ? "alice" : "bob";
    ASSERT_EQ(e->speakers_size(), 5);
    if (e->speakers(0).name() == truth_name) ++correct;
  }
  // Windows ending at 0.05 … 5.95 s and 10.05 … 20 s: 119 + 200 = 319 cycles, 5 % missed
  // (binomial σ of the count ≈ 3.9; allow 16).
  EXPECT_NEAR(static_cast<double>(speakers.size()), 319 * 0.95, 16.0);
  // p_correct 0.8 over ~303 events: σ ≈ 2.3 %; allow 9 % (four σ).
  EXPECT_NEAR(static_cast<double>(correct) / static_cast<double>(speakers.size()), 0.8, 0.09);
}

TEST_F(Events, StampedLikeRealNodesAndOrdered) {
  const Scene s = load(kAliceAt20, "[{t_s: 0, yaw_deg: 0}, {t_s: 10, yaw_deg: 40}]");
  const auto truth = compute_truth(s);
  const EventNoise noise;
  const auto events = simulate_events(s, truth, noise, 9);
  const std::map<std::string, double> delay_ms{{"sound", noise.sound.delay_ms},
                                               {"face", noise.face.delay_ms},
                                               {"speaker", noise.speaker.delay_ms},
                                               {"stereo", noise.stereo.delay_ms},
                                               {"motor", noise.motor.delay_ms}};
  std::map<std::string, std::uint64_t> last_seq;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto& h = events[i].header();
    ASSERT_TRUE(delay_ms.count(h.node())) << h.node();
    EXPECT_EQ(h.sequence(), ++last_seq[h.node()]) << h.node();  // 1, 2, 3, … per node
    EXPECT_EQ(h.capture_time_ns(), events[i].capture_time_ns);
    EXPECT_EQ(events[i].arrival_time_ns - events[i].capture_time_ns,
              std::llround(delay_ms.at(h.node()) * 1e6));
    if (i > 0) {
      EXPECT_GE(events[i].capture_time_ns, events[i - 1].capture_time_ns);
    }
  }
  EXPECT_EQ(last_seq.size(), 5u);
  EXPECT_EQ(last_seq["motor"], 201u);  // 0, 100 ms, … 20 s
  // Motor: the truth's yaw; turning at 4°/s in the first 10 s marks sound events.
  for (const auto* m : of_type<v1::MotorState>(events)) {
    const TruthFrame& f = truth_at_ns(truth, m->header().capture_time_ns());
    EXPECT_NEAR(m->body_yaw_deg(), f.body_yaw_deg, 1e-9);
    if (f.t_s > 0.05 && f.t_s < 9.95) {
      EXPECT_NEAR(m->velocity_deg_s(), 4.0, 1e-6);
    }
  }
  for (const auto* e : of_type<v1::SoundEvent>(events)) {
    const double t = static_cast<double>(e->header().capture_time_ns()) * 1e-9;
    if (t > 0.05 && t < 9.95) {
      EXPECT_TRUE(e->motor_noise());
    }
    if (t > 10.05) {
      EXPECT_FALSE(e->motor_noise());
    }
  }
  const auto by_arrival = sorted_by_arrival(events);
  ASSERT_EQ(by_arrival.size(), events.size());
  for (std::size_t i = 1; i < by_arrival.size(); ++i)
    EXPECT_GE(by_arrival[i].arrival_time_ns, by_arrival[i - 1].arrival_time_ns);
}

TEST_F(Events, SameSeedSameEventsOtherSeedOtherNoise) {
  const Scene s = load(kAliceAt20);
  const auto truth = compute_truth(s);
  const EventNoise noise;
  const auto a = simulate_events(s, truth, noise, 42);
  const auto b = simulate_events(s, truth, noise, 42);
  const auto c = simulate_events(s, truth, noise, 43);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].arrival_time_ns, b[i].arrival_time_ns);
    EXPECT_EQ(a[i].proto().SerializeAsString(), b[i].proto().SerializeAsString());
  }
  std::string sa, sc;
  for (const auto& e : a) sa += e.proto().SerializeAsString();
  for (const auto& e : c) sc += e.proto().SerializeAsString();
  EXPECT_NE(sa, sc);
}

TEST_F(Events, EventLogHoldsEveryEventInArrivalOrder) {
  const Scene s = load(kAliceAt20);
  const auto truth = compute_truth(s);
  const auto events = simulate_events(s, truth, EventNoise{}, 10);
  for (const char* name : {"events.siglog", "events.jsonl"}) {
    const auto path = dir_ / name;
    write_event_log(path, events);
    auto reader = eventlog::open_log_reader(path.string());
    std::map<v1::MessageType, std::size_t> counts;
    clock::Nanos last = 0;
    std::size_t n = 0;
    while (auto r = reader->next()) {
      ++n;
      EXPECT_GE(r->arrival_time_ns, last);
      last = r->arrival_time_ns;
      ++counts[r->type];
      EXPECT_NE(eventlog::parse_event(*r), nullptr);
      EXPECT_EQ(r->source, "sig-scene");
    }
    EXPECT_FALSE(reader->error().has_value());
    EXPECT_EQ(n, events.size()) << name;
    EXPECT_EQ(counts[v1::SOUND_EVENT], of_type<v1::SoundEvent>(events).size());
    EXPECT_EQ(counts[v1::MOTOR_STATE], of_type<v1::MotorState>(events).size());
  }
}

TEST_F(Events, RejectsBadSettings) {
  const Scene s = load(kAliceAt20);
  EXPECT_THROW(simulate_events(s, {}, EventNoise{}, 1), std::invalid_argument);
  const auto truth = compute_truth(s);
  EventNoise bad;
  bad.face.p_correct = 1.5;
  EXPECT_THROW(simulate_events(s, truth, bad, 1), std::invalid_argument);
  EventNoise zero;
  zero.sound.cycle_ms = 0.0;
  EXPECT_THROW(simulate_events(s, truth, zero, 1), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::sim

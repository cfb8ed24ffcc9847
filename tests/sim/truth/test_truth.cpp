// Ground truth from a scene: hand-computed directions and distances, the body turn, interval and
// field-of-view flags, occluders, and the JSON-lines file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "../scene/scene_test_util.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::sim {
namespace {

using sigtrack::testing::TempDir;
using testing::kBaseScene;
using testing::replaced;

// Hand values are given to 4 decimals; exact ones (sums of key-frame values) to 1e-9.
constexpr double kHand = 1e-4;
constexpr double kExact = 1e-9;

class Truth : public ::testing::Test {
 protected:
  Scene load(const std::string& text) {
    testing::write_media(dir_);
    return load_scene(dir_.write("scene.yaml", text));
  }
  TempDir dir_{"sim-truth"};
};

TEST_F(Truth, KnownPositionGivesHandComputedDirection) {
  const Scene s = load(std::string(kBaseScene));
  // Robot at (1, 2.5), camera 1.2 m high. Alice at (3, 2.5), head 1.6 m: straight ahead, 2 m,
  // 0.4 m above the camera → atan(0.2) = 11.3099°. Bob at (1, 4.5): 90° left, 2 m.
  const TruthFrame f = truth_at(s, 0.0, 0.0);
  ASSERT_EQ(f.people.size(), 2u);
  EXPECT_NEAR(f.people[0].world_azimuth_deg, 0.0, kExact);
  EXPECT_NEAR(f.people[0].distance_m, 2.0, kExact);
  EXPECT_NEAR(f.people[0].elevation_deg, 11.3099, kHand);
  EXPECT_NEAR(f.people[1].world_azimuth_deg, 90.0, kExact);
  EXPECT_NEAR(f.people[1].distance_m, 2.0, kExact);
  // At t = 2 s Alice is half-way to (3, 4.5): (3, 3.5), i.e. (2, 1) from the robot:
  // atan(1/2) = 26.5651°, √5 = 2.2361 m; the body has turned 12° (0 → 30° over 5 s).
  const TruthFrame g = truth_at(s, 2.0, body_yaw_at(s, 2.0));
  EXPECT_NEAR(g.body_yaw_deg, 12.0, kExact);
  EXPECT_NEAR(g.people[0].x_m, 3.0, kExact);
  EXPECT_NEAR(g.people[0].y_m, 3.5, kExact);
  EXPECT_NEAR(g.people[0].world_azimuth_deg, 26.5651, kHand);
  EXPECT_NEAR(g.people[0].body_azimuth_deg, 14.5651, kHand);
  EXPECT_NEAR(g.people[0].distance_m, 2.2361, kHand);
}

TEST_F(Truth, TurningTheBodyShiftsBodyAzimuths) {
  const Scene s = load(std::string(kBaseScene));
  for (const double t : {0.0, 1.5, 3.7}) {
    const TruthFrame straight = truth_at(s, t, 0.0);
    const TruthFrame turned = truth_at(s, t, 30.0);
    for (std::size_t i = 0; i < straight.people.size(); ++i) {
      EXPECT_NEAR(turned.people[i].world_azimuth_deg, straight.people[i].world_azimuth_deg, kExact);
      EXPECT_NEAR(geometry::angle_diff_deg(turned.people[i].body_azimuth_deg,
                                           straight.people[i].body_azimuth_deg),
                  -30.0, kExact);
    }
  }
}

TEST_F(Truth, FieldOfViewFollowsTheBodyYaw) {
  const Scene s = load(std::string(kBaseScene));
  // hfov 60°: Alice straight ahead in the world is in view while |yaw| < 30°.
  EXPECT_TRUE(truth_at(s, 0.0, 0.0).people[0].in_view);
  EXPECT_TRUE(truth_at(s, 0.0, 29.0).people[0].in_view);
  EXPECT_FALSE(truth_at(s, 0.0, 31.0).people[0].in_view);
  EXPECT_FALSE(truth_at(s, 0.0, -31.0).people[0].in_view);
  // Bob at 90° is out of sight at yaw 0 and in sight when the body faces him.
  EXPECT_FALSE(truth_at(s, 0.0, 0.0).people[1].in_view);
  EXPECT_FALSE(truth_at(s, 0.0, 0.0).people[1].face_visible);
  EXPECT_TRUE(truth_at(s, 0.0, 85.0).people[1].in_view);
  EXPECT_TRUE(truth_at(s, 0.0, 85.0).people[1].face_visible);
}

TEST_F(Truth, FlagsFollowTheIntervals) {
  const Scene s = load(std::string(kBaseScene));
  const auto frames = compute_truth(s);
  ASSERT_EQ(frames.size(), 1001u);  // 0, 10 ms, ..., 10 s
  EXPECT_NEAR(frames[250].t_s, 2.5, kExact);
  EXPECT_NEAR(frames[250].body_yaw_deg, 15.0, kExact);
  // Alice speaks in [1, 3) and [5, 8).
  EXPECT_FALSE(frames[99].people[0].speaking);
  EXPECT_TRUE(frames[100].people[0].speaking);
  EXPECT_TRUE(frames[299].people[0].speaking);
  EXPECT_FALSE(frames[300].people[0].speaking);
  EXPECT_TRUE(frames[500].people[0].speaking);
  EXPECT_FALSE(frames[800].people[0].speaking);
  EXPECT_FALSE(frames[150].people[1].speaking);  // Bob never speaks
  // Looking away in [2, 2.5): in view but no face.
  EXPECT_TRUE(frames[210].people[0].in_view);
  EXPECT_TRUE(frames[210].people[0].looking_away);
  EXPECT_FALSE(frames[210].people[0].face_visible);
  EXPECT_TRUE(frames[260].people[0].face_visible);
}

TEST_F(Truth, OccluderHidesAFace) {
  const auto box = replaced(kBaseScene, "occluders: []",
                            "occluders:\n  - {kind: box, center_m: [2, 2.5], size_m: [0.2, 0.2], "
                            "height_m: 2}");
  const Scene s = load(box);
  const PersonTruth alice = truth_at(s, 0.0, 0.0).people[0];
  EXPECT_TRUE(alice.in_view);
  EXPECT_TRUE(alice.occluded);
  EXPECT_FALSE(alice.face_visible);
  EXPECT_FALSE(truth_at(s, 0.0, 0.0).people[1].occluded);  // Bob's line of sight is clear

  // A box lower than the sight line (1.2 m → 1.6 m) hides nothing.
  const Scene low = load(replaced(box, "height_m: 2}", "height_m: 1.0}"));
  EXPECT_FALSE(truth_at(low, 0.0, 0.0).people[0].occluded);
}

TEST(LineOfSight, BoxAndPole) {
  Occluder box;
  box.kind = OccluderKind::kBox;
  box.x_m = 2.0;
  box.y_m = 0.0;
  box.size_x_m = 0.5;
  box.size_y_m = 0.5;
  box.height_m = 2.0;
  EXPECT_TRUE(blocks_line_of_sight(box, 0, 0, 1, 4, 0, 1));
  EXPECT_TRUE(blocks_line_of_sight(box, 0, 0.2, 1, 4, 0.2, 1));   // inside the 0.25 half-width
  EXPECT_FALSE(blocks_line_of_sight(box, 0, 0.3, 1, 4, 0.3, 1));  // passes beside it
  EXPECT_FALSE(blocks_line_of_sight(box, 0, 0, 1, 1.5, 0, 1));    // stops short of it
  EXPECT_FALSE(blocks_line_of_sight(box, 0, 0, 1, 0, 4, 1));      // another direction

  Occluder pole;
  pole.kind = OccluderKind::kPole;
  pole.x_m = 2.0;
  pole.y_m = 1.0;
  pole.radius_m = 0.1;
  pole.height_m = 2.0;
  // The diagonal (0,0)→(4,2) passes through (2,1), the pole's axis.
  EXPECT_TRUE(blocks_line_of_sight(pole, 0, 0, 1, 4, 2, 1));
  // (0,0)→(4,0) passes 1 m from it.
  EXPECT_FALSE(blocks_line_of_sight(pole, 0, 0, 1, 4, 0, 1));
}

TEST_F(Truth, JsonLinesRoundTrip) {
  const Scene s = load(std::string(kBaseScene));
  const auto frames = compute_truth(s, 0.5);
  ASSERT_EQ(frames.size(), 21u);
  const auto path = dir_.path() / "truth.jsonl";
  write_truth_jsonl(path, frames);
  EXPECT_EQ(read_truth_jsonl(path), frames);

  std::ostringstream out;
  write_truth_jsonl(out, {frames.front()});
  const std::string line = out.str();
  EXPECT_EQ(line.back(), '\n');
  EXPECT_NE(line.find("\"world_azimuth_deg\":"), std::string::npos) << line;
  EXPECT_NE(line.find("\"name\":\"alice\""), std::string::npos) << line;
}

TEST(TruthReader, BadLineNamesItsLine) {
  std::istringstream in("{\"t_s\":0,\"body_yaw_deg\":0,\"people\":[]}\n{\"t_s\": oops}\n");
  try {
    read_truth_jsonl(in, "truth.jsonl");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truth.jsonl:2:"), std::string::npos) << e.what();
  }
  std::istringstream missing_field("{\"t_s\":0,\"people\":[]}\n");
  EXPECT_THROW(read_truth_jsonl(missing_field, "x"), std::runtime_error);
}

}  // namespace
}  // namespace sigtrack::sim

namespace sigtrack::sim {
namespace {

// The bundled paper-2 scene follows the t1..t10 story its comments tell (checked by hand from
// its key-frames: see the comments in config/scenes/paper2-two-speakers.yaml).
TEST(Paper2Scene, TimelineOfTheStory) {
  // Missing data is a failure, never a skip (DATA.md): name what to install.
  ASSERT_TRUE(std::filesystem::is_directory("/usr/share/asterisk/sounds/it_IT_m_Carlo"))
      << "needs the Debian package asterisk-core-sounds-it-wav (scripts/setup.sh)";
  ASSERT_FALSE(default_data_dir().empty())
      << "needs ../shared beside the checkout, or SIG_DATA_DIR";
  const char* env = std::getenv("SIGTRACK_SOURCE_DIR");
  const std::filesystem::path src = env != nullptr ? env : SIGTRACK_TEST_SOURCE_DIR;
  const Scene s = load_scene(src / "config/scenes/paper2-two-speakers.yaml");
  const auto at = [&](double t) { return truth_at(s, t, body_yaw_at(s, t)); };
  const auto frames = compute_truth(s);
  ASSERT_EQ(frames.size(), 2001u);

  // Start: A at 100°, 2 m, silent and unseen.
  EXPECT_NEAR(at(0.0).people[0].world_azimuth_deg, 100.0, 0.05);  // key-frame rounded to 1 mm
  EXPECT_NEAR(at(0.0).people[0].distance_m, 2.0, 0.002);
  EXPECT_FALSE(at(0.5).people[0].speaking);
  // t1: A talks, out of sight even after the full 60° turn (body azimuth 40° > 30°).
  EXPECT_TRUE(at(1.0).people[0].speaking);
  EXPECT_FALSE(at(3.0).people[0].in_view);
  // t3: walking in front he comes into sight.
  EXPECT_TRUE(at(5.0).people[0].face_visible);
  EXPECT_FALSE(at(6.0).people[0].face_visible);  // Fig. 7's fragment at 6 s
  // t6: both talk, B out of sight.
  EXPECT_TRUE(at(11.0).people[0].speaking);
  EXPECT_TRUE(at(11.0).people[1].speaking);
  EXPECT_FALSE(at(11.0).people[1].in_view);
  EXPECT_TRUE(at(11.0).people[0].in_view);
  // t7: turning to B loses A (yaw passes 0 at 11.3 s); t8: B in sight from 12.1 s, then pauses.
  EXPECT_FALSE(at(11.5).people[0].in_view);
  EXPECT_FALSE(at(12.0).people[1].in_view);
  EXPECT_TRUE(at(12.5).people[1].face_visible);
  EXPECT_FALSE(at(14.0).people[1].speaking);
  // t10: B talks again and stays tracked to the end.
  EXPECT_TRUE(at(16.0).people[1].speaking);
  EXPECT_TRUE(at(19.9).people[1].face_visible);
}

// Closed loop: the truth follows the recorded body yaw, not the scene's script (0° -> 30° over
// 5 s). The recorded body stays at 0° until 4 s, then turns to 80° at 5 s: Bob (world 90°) comes
// into view (hfov 60°) once the body passes 60°, i.e. after 4.75 s; by the script he never does.
TEST_F(Truth, ClosedLoopTruthFollowsTheRecordedYaw) {
  const Scene s = load(std::string(kBaseScene));
  const std::vector<YawSample> yaw{{-1.0, 0.0}, {4.0, 0.0}, {5.0, 80.0}};
  const auto frames = compute_truth_for_yaw(s, yaw);
  ASSERT_EQ(frames.size(), 1001U);                     // 10 s every 10 ms
  EXPECT_NEAR(frames[300].body_yaw_deg, 0.0, kExact);  // the script says 18°
  const auto& at45 = frames[450];
  EXPECT_NEAR(at45.body_yaw_deg, 40.0, kExact);
  EXPECT_NEAR(at45.people[1].world_azimuth_deg, 90.0, kHand);
  EXPECT_NEAR(at45.people[1].body_azimuth_deg, 50.0, kHand);
  EXPECT_FALSE(frames[470].people[1].in_view);                            // body 56°: Bob at +34°
  EXPECT_TRUE(frames[480].people[1].in_view);                             // body 64°: Bob at +26°
  EXPECT_FALSE(truth_at(s, 4.8, body_yaw_at(s, 4.8)).people[1].in_view);  // the script's view
  EXPECT_NEAR(frames[900].body_yaw_deg, 80.0, kExact);  // held after the last sample
}

TEST(YawInterpolation, TakesTheShortWayThrough180Degrees) {
  const std::vector<YawSample> yaw{{0.0, 170.0}, {1.0, -170.0}};
  EXPECT_NEAR(std::abs(interpolate_yaw_deg(yaw, 0.5)), 180.0, kExact);
  EXPECT_NEAR(interpolate_yaw_deg(yaw, 0.25), 175.0, kExact);
  EXPECT_THROW(interpolate_yaw_deg({}, 0.0), std::invalid_argument);
}

TEST_F(Truth, ClosedLoopTruthRefusesUnorderedSamples) {
  const Scene s = load(std::string(kBaseScene));
  EXPECT_THROW(compute_truth_for_yaw(s, {{1.0, 0.0}, {0.5, 0.0}}), std::invalid_argument);
  EXPECT_THROW(compute_truth_for_yaw(s, {}), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::sim

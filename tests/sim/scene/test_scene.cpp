// Scene files: a valid scene reads into the right fields; every kind of mistake is a ConfigError
// naming the file, the line and the dotted key of the bad value.
#include <gtest/gtest.h>

#include <cmath>

#include "scene_test_util.hpp"
#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim {
namespace {

using sigtrack::testing::TempDir;
using testing::error_of;
using testing::kBaseScene;
using testing::line_of;
using testing::replaced;

class SceneFile : public ::testing::Test {
 protected:
  void SetUp() override { testing::write_media(dir_); }
  std::filesystem::path write(std::string_view text) { return dir_.write("scene.yaml", text); }

  // Loads `text`, expects an error at the line holding `marker` with `key`.
  void expect_error(const std::string& text, std::string_view marker, const std::string& key) {
    const auto path = write(text);
    const auto e = error_of([&] { load_scene(path); });
    EXPECT_EQ(e.file(), path.string()) << e.what();
    EXPECT_EQ(e.line(), line_of(text, marker)) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }

  TempDir dir_{"sim-scene"};
};

TEST_F(SceneFile, ValidSceneReadsEveryField) {
  const Scene s = load_scene(write(kBaseScene));
  EXPECT_EQ(s.duration_s, 10.0);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.room.size_m[2], 3.0);
  EXPECT_EQ(s.robot.head_model, HeadModelKind::kSphere);
  ASSERT_EQ(s.robot.mics.size(), 4u);
  EXPECT_EQ(s.robot.mics[2].name, "inner_left");
  EXPECT_EQ(s.robot.mics[2].position_m.x_m, -0.05);
  EXPECT_EQ(s.robot.camera.hfov_deg, 60.0);
  EXPECT_EQ(s.robot.stereo_baseline_m, 0.12);
  ASSERT_EQ(s.people.size(), 2u);
  const Person& alice = s.people[0];
  EXPECT_EQ(alice.face_images.at(0), dir_.path() / "faces/alice.pgm");  // relative to the file
  EXPECT_EQ(alice.voice.at(0), dir_.path() / "voice/alice.wav");
  EXPECT_EQ(alice.f0_hz, 210.0);
  EXPECT_EQ(alice.head_height_m, 1.6);  // default
  ASSERT_EQ(alice.speaking.size(), 2u);
  EXPECT_EQ(alice.speaking[1].start_s, 5.0);
  EXPECT_EQ(alice.looking_away.size(), 1u);
  EXPECT_TRUE(alice.arm_out.empty());
  ASSERT_EQ(s.body_yaw.size(), 2u);
  EXPECT_EQ(s.body_yaw[1].yaw_deg, 30.0);
  EXPECT_TRUE(s.occluders.empty());
}

TEST_F(SceneFile, InterpolatesKeyframes) {
  const Scene s = load_scene(write(kBaseScene));
  const auto mid = person_position_at(s.people[0], 1.0);  // a quarter of the way 2.5 → 4.5
  EXPECT_DOUBLE_EQ(mid.x_m, 3.0);
  EXPECT_DOUBLE_EQ(mid.y_m, 3.0);
  EXPECT_DOUBLE_EQ(mid.z_m, 1.6);
  EXPECT_DOUBLE_EQ(person_position_at(s.people[0], 9.0).y_m, 4.5);  // held after the last
  EXPECT_DOUBLE_EQ(person_position_at(s.people[1], 3.0).x_m, 1.0);  // a single key-frame
  EXPECT_DOUBLE_EQ(body_yaw_at(s, 2.5), 15.0);
  EXPECT_DOUBLE_EQ(body_yaw_at(s, 7.0), 30.0);
}

TEST_F(SceneFile, KeyframeTimesMustIncrease) {
  const auto text = replaced(kBaseScene, "{t_s: 4, x_m: 3.0", "{t_s: 0, x_m: 3.0");
  expect_error(text, "{t_s: 0, x_m: 3.0, y_m: 4.5}", "people[0].trajectory[1].t_s");
}

TEST_F(SceneFile, PersonOutsideTheRoom) {
  const auto text = replaced(kBaseScene, "x_m: 3.0, y_m: 4.5", "x_m: 3.0, y_m: 5.5");
  expect_error(text, "y_m: 5.5", "people[0].trajectory[1].y_m");
}

TEST_F(SceneFile, IntervalPastTheDuration) {
  const auto text = replaced(kBaseScene, "{start_s: 5, end_s: 8}", "{start_s: 5, end_s: 12}");
  expect_error(text, "end_s: 12", "people[0].speaking[1].end_s");
}

TEST_F(SceneFile, IntervalsOutOfOrder) {
  const auto text = replaced(kBaseScene, "{start_s: 5, end_s: 8}", "{start_s: 2, end_s: 8}");
  expect_error(text, "{start_s: 2, end_s: 8}", "people[0].speaking[1].start_s");
}

TEST_F(SceneFile, IntervalEndingBeforeItStarts) {
  const auto text = replaced(kBaseScene, "{start_s: 2, end_s: 2.5}", "{start_s: 2, end_s: 1.5}");
  expect_error(text, "end_s: 1.5", "people[0].looking_away[0].end_s");
}

TEST_F(SceneFile, MissingFaceImage) {
  const auto text = replaced(kBaseScene, "faces/bob.pgm", "faces/nobody.pgm");
  const auto path = write(text);
  const auto e = error_of([&] { load_scene(path); });
  EXPECT_EQ(e.line(), line_of(text, "faces/nobody.pgm"));
  EXPECT_EQ(e.key(), "people[1].face_images[0]");
  EXPECT_NE(std::string(e.what()).find("nobody.pgm"), std::string::npos) << e.what();
}

TEST_F(SceneFile, UnknownKeyIsATypo) {
  const auto text = replaced(kBaseScene, "    arm_out: []", "    arm_outt: []");
  expect_error(text, "arm_outt", "people[0].arm_outt");
}

TEST_F(SceneFile, BodyYawOutsideTheLimits) {
  const auto text = replaced(kBaseScene, "yaw_deg: 30}", "yaw_deg: 120}");
  expect_error(text, "yaw_deg: 120", "body_yaw[1].yaw_deg");
}

TEST_F(SceneFile, UnknownHeadModel) {
  const auto text = replaced(kBaseScene, "model: sphere", "model: cube");
  expect_error(text, "model: cube", "robot.head.model");
}

TEST_F(SceneFile, WrongLengthList) {
  const auto text = replaced(kBaseScene, "right_ear: [0, -0.09, 0]", "right_ear: [0, -0.09]");
  expect_error(text, "right_ear", "robot.mics.right_ear");
}

TEST_F(SceneFile, DuplicateNames) {
  const auto text = replaced(kBaseScene, "name: bob", "name: alice");
  const auto path = write(text);
  const auto e = error_of([&] { load_scene(path); });
  EXPECT_EQ(e.key(), "people[1].name");
  EXPECT_EQ(e.line(), line_of(text, "  - name: alice\n    face_images: [faces/bob"));
}

TEST_F(SceneFile, SpeakerWithoutVoice) {
  const auto text = replaced(kBaseScene, "    voice: [voice/alice.wav]\n", "");
  const auto path = write(text);
  const auto e = error_of([&] { load_scene(path); });
  EXPECT_EQ(e.key(), "people[0].voice");
}

TEST_F(SceneFile, OccluderOutsideTheRoom) {
  const auto text = replaced(kBaseScene, "occluders: []",
                             "occluders:\n  - {kind: pole, center_m: [7, 1], radius_m: 0.1, "
                             "height_m: 2}");
  expect_error(text, "center_m: [7, 1]", "occluders[0].center_m");
}

TEST_F(SceneFile, DataDirPrefixAndAbsolutePaths) {
  const TempDir data("sim-data");
  data.write("orl_faces/s3/6.pgm", "stand-in");
  const auto abs_voice = dir_.write("elsewhere/bob.wav", "stand-in");
  auto text = replaced(kBaseScene, "[faces/alice.pgm]", "[$SIG_DATA_DIR/orl_faces/s3/6.pgm]");
  text = replaced(text, "[faces/bob.pgm]", "['${SIG_DATA_DIR}/orl_faces/s3/6.pgm']");
  text = replaced(text, "[voice/bob.wav]", "[" + abs_voice.string() + "]");
  SceneOptions options;
  options.data_dir = data.path();
  const Scene s = load_scene(write(text), options);
  EXPECT_EQ(s.people[0].face_images.at(0), data.path() / "orl_faces/s3/6.pgm");
  EXPECT_EQ(s.people[1].face_images.at(0), data.path() / "orl_faces/s3/6.pgm");
  EXPECT_EQ(s.people[1].voice.at(0), abs_voice);
}

TEST(ResolveScenePath, Forms) {
  EXPECT_EQ(resolve_scene_path("$SIG_DATA_DIR/a/b.pgm", "/scenes", "/data"), "/data/a/b.pgm");
  EXPECT_EQ(resolve_scene_path("${SIG_DATA_DIR}/a.pgm", "/scenes", "/data"), "/data/a.pgm");
  EXPECT_EQ(resolve_scene_path("/usr/share/x.wav", "/scenes", "/data"), "/usr/share/x.wav");
  EXPECT_EQ(resolve_scene_path("../v/x.wav", "/scenes/s", "/data"), "/scenes/v/x.wav");
  // Only the whole variable name is a prefix.
  EXPECT_EQ(resolve_scene_path("$SIG_DATA_DIRX/a", "/scenes", "/data"), "/scenes/$SIG_DATA_DIRX/a");
}

}  // namespace
}  // namespace sigtrack::sim

namespace sigtrack::sim {
namespace {

// Lists of intervals, occluders and yaw key-frames may be written empty, null or not at all.
TEST(SceneFileLists, EmptyNullOrAbsent) {
  sigtrack::testing::TempDir dir("sim-scene-lists");
  testing::write_media(dir);
  auto text = testing::replaced(testing::kBaseScene, "    arm_out: []\n", "    arm_out:\n");
  text = testing::replaced(text, "occluders: []\n", "");
  text = testing::replaced(text, "    voice: [voice/bob.wav]\n", "    voice:\n");
  const Scene s = load_scene(dir.write("scene.yaml", text));
  EXPECT_TRUE(s.people[0].arm_out.empty());
  EXPECT_TRUE(s.occluders.empty());
  EXPECT_TRUE(s.people[1].voice.empty());  // bob never speaks
}

}  // namespace
}  // namespace sigtrack::sim

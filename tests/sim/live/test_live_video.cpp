// The simulator's live camera and stereo sources (sim/live): when the motor turns the body, the
// face moves to where the camera model projects it; the stereo pair follows the same yaw; frames
// come on the scene clock; a bad scene path is a SourceError naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

#include "../../support/temp_dir.hpp"
#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sim/live_sources.hpp"
#include "sigtrack/sim/video.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
namespace geo = geometry;
using clock::Nanos;
using sources::Pace;

constexpr Nanos kSec = clock::kNanosPerSecond;

// The robot at (1, 2.5) facing +x; one person 2 m ahead and 0.3 m to the left (world azimuth
// 8.5 deg), facing the robot all along; 2 s at 30 fps.
std::string scene_yaml() {
  return R"(duration_s: 2.0
seed: 7
room: {size_m: [6.0, 5.0, 2.7], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
  - name: p1
    face_images: [$SIG_DATA_DIR/data/orl_faces/s1/6.pgm]
    voice: [/usr/share/sounds/alsa/Front_Center.wav]
    face_width_m: 0.16
    f0_hz: 120
    head_height_m: 1.6
    trajectory: [{t_s: 0.0, x_m: 3.0, y_m: 2.8}]
    speaking: []
)";
}

bool have_faces() {
  const fs::path data = default_data_dir();
  return !data.empty() && fs::exists(data / "data/orl_faces/s1/6.pgm");
}
#define REQUIRE_FACES() \
  if (!have_faces()) GTEST_FAIL() << "needs the ORL faces under $SIG_DATA_DIR (DATA.md)"

// The body turns +15 deg at 60 deg/s from 0.5 s (still again from 0.75 s), reported every 10 ms.
std::shared_ptr<BodyYawFeed> turning_feed(Nanos start_ns) {
  auto feed = std::make_shared<BodyYawFeed>();
  for (int k = 0; k <= 200; ++k) {
    const double t = k / 100.0;
    const double yaw = std::clamp(60.0 * (t - 0.5), 0.0, 15.0);
    const double v = t >= 0.5 && t < 0.75 ? 60.0 : 0.0;
    feed->update({start_ns + k * 10 * clock::kNanosPerMilli, yaw, v});
  }
  return feed;
}

sources::VideoSourceOptions options(Pace pace, std::optional<Nanos> start = std::nullopt) {
  sources::VideoSourceOptions o;
  o.pace = pace;
  o.start_time_ns = start;
  return o;
}

sources::InputUri uri(const fs::path& p) { return sources::parse_input_uri("sim:" + p.string()); }

LiveSourceOptions quiet() {
  LiveSourceOptions o;
  o.video.sensor_noise_sigma = 0.0;
  return o;
}

// Best match of the face image (scales 0.9..1.1 of the expected width) in a window around `c`.
struct Match {
  double score = -1;
  cv::Point2d centre;
};
Match find_face_near(const cv::Mat& bgr, const cv::Mat& face, double width_px, geo::Pixel c) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const int radius = 40;
  const int half_w = static_cast<int>(width_px * 0.6) + radius;
  const int half_h = static_cast<int>(width_px * 0.6 * kFaceAspect) + radius;
  const cv::Rect roi = cv::Rect(static_cast<int>(c.u) - half_w, static_cast<int>(c.v) - half_h,
                                2 * half_w, 2 * half_h) &
                       cv::Rect(0, 0, grey.cols, grey.rows);
  Match best;
  for (double k = 0.90; k <= 1.1001; k += 0.01) {
    const int w = static_cast<int>(std::lround(width_px * k));
    const int h = static_cast<int>(std::lround(w * kFaceAspect));
    cv::Mat templ, result;
    cv::resize(face, templ, {w, h}, 0, 0, cv::INTER_AREA);
    cv::matchTemplate(grey(roi), templ, result, cv::TM_CCOEFF_NORMED);
    double v = 0;
    cv::Point loc;
    cv::minMaxLoc(result, nullptr, &v, nullptr, &loc);
    if (v > best.score) best = {v, {roi.x + loc.x + w / 2.0, roi.y + loc.y + h / 2.0}};
  }
  return best;
}

TEST(LiveVideo, FaceMovesWhereTheCameraModelProjectsItAfterTheTurn) {
  REQUIRE_FACES();
  testing::TempDir tmp("live-video");
  const auto path = tmp.write("scene.yaml", scene_yaml());
  const Scene scene = load_scene(path);
  const Nanos start = 4 * kSec;
  clock::ManualClock clock(0);
  const auto source = open_live_video_source(uri(path), options(Pace::kFast, start), clock,
                                             turning_feed(start), quiet());
  EXPECT_EQ(source->fps(), 30.0);
  EXPECT_EQ(source->size(), cv::Size(640, 480));
  std::vector<sources::VideoFrame> frames;
  while (auto f = source->read()) frames.push_back(std::move(*f));
  ASSERT_EQ(frames.size(), 60u);  // k / 30 < 2 s
  EXPECT_EQ(frames[30].index, 30u);
  EXPECT_EQ(frames[30].capture_time_ns, start + kSec);

  const geo::PinholeCamera cam = scene.robot.camera.model();
  const cv::Mat face = FaceImages::load(scene).per_person[0][0];
  auto expected = [&](double t_s, double yaw_deg) {
    const geo::BodyPose pose{{scene.robot.x_m, scene.robot.y_m, scene.robot.head_height_m},
                             yaw_deg};
    const geo::Point3 head = geo::world_to_body(person_position_at(scene.people[0], t_s), pose);
    return std::pair{*cam.project(head), scene.people[0].face_width_m * cam.fx_px() / head.x_m};
  };
  // Frame 9 (0.3 s): before the turn, yaw 0. Frame 30 (1.0 s): after it, yaw 15.
  const auto [before_px, before_w] = expected(0.3, 0.0);
  const auto [after_px, after_w] = expected(1.0, 15.0);
  ASSERT_GT(after_px.u - before_px.u, 100.0) << "a 15 deg turn moves the face ~170 px right";
  const Match before = find_face_near(frames[9].image, face, before_w, before_px);
  const Match after = find_face_near(frames[30].image, face, after_w, after_px);
  EXPECT_GT(before.score, 0.9);
  EXPECT_GT(after.score, 0.9);
  // 2 px: template positions are whole pixels and the scale search is in 1 % steps.
  EXPECT_NEAR(before.centre.x, before_px.u, 2.0);
  EXPECT_NEAR(after.centre.x, after_px.u, 2.0);
  EXPECT_NEAR(after.centre.y, after_px.v, 2.0);
}

TEST(LiveVideo, StereoPairFollowsTheMotorAndTheSceneClock) {
  REQUIRE_FACES();
  testing::TempDir tmp("live-video");
  const auto path = tmp.write("scene.yaml", scene_yaml());
  const Scene scene = load_scene(path);
  const Nanos start = 0;
  clock::ManualClock clock(start);
  const auto source = open_live_stereo_source(uri(path), options(Pace::kRealtime, start), clock,
                                              turning_feed(start), quiet());
  // Realtime on a ManualClock: each read sleeps (jumps) to its frame's time.
  std::optional<sources::StereoFramePair> pair;
  for (int k = 0; k <= 30; ++k) {
    pair = source->read();
    ASSERT_TRUE(pair);
    EXPECT_EQ(clock.now_ns(), static_cast<Nanos>(std::llround(k * kSec / 30.0))) << k;
  }
  // Frame 30 (1.0 s) is the renderer's view at the motor's yaw then (15 deg), not the open-loop
  // yaw (0): the same renderer, seeded by the scene, gives the same bytes.
  VideoRenderer renderer(scene, FaceImages::load(scene), quiet().video);
  const StereoFrame at_15 = renderer.stereo_frame(1.0, 15.0);
  EXPECT_EQ(cv::norm(pair->left, at_15.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(pair->right, at_15.right, cv::NORM_INF), 0.0);
  const StereoFrame at_0 = renderer.stereo_frame(1.0, 0.0);
  EXPECT_GT(cv::norm(pair->left, at_0.left, cv::NORM_L1), 0.0);
  EXPECT_EQ(pair->capture_time_ns, kSec);
}

TEST(LiveVideo, LateCameraStartsAtThePresentFrame) {
  REQUIRE_FACES();
  testing::TempDir tmp("live-video");
  const auto path = tmp.write("scene.yaml", scene_yaml());
  const Nanos start = 10 * kSec;
  clock::ManualClock clock(start + kSec / 2 + 1);  // just after frame 15's time
  const auto source =
      open_live_video_source(uri(path), options(Pace::kRealtime, start), clock, nullptr, quiet());
  const auto f = source->read();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 0u);  // the stream's first frame
  EXPECT_EQ(f->capture_time_ns, start + static_cast<Nanos>(std::llround(16 * kSec / 30.0)));
}

TEST(LiveVideo, BadScenePathIsASourceErrorNamingTheFile) {
  clock::ManualClock clock;
  const fs::path missing = "/nonexistent/dir/camera-scene.yaml";
  for (int kind = 0; kind < 2; ++kind) {
    try {
      if (kind == 0) open_live_video_source(uri(missing), options(Pace::kFast), clock, nullptr);
      if (kind == 1) open_live_stereo_source(uri(missing), options(Pace::kFast), clock, nullptr);
      FAIL() << "expected a SourceError";
    } catch (const sources::SourceError& e) {
      EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    }
  }
}

TEST(LiveVideo, RegisteredBackendsOpenSimInputsOfAllThreeKinds) {
  register_live_sources(std::make_shared<BodyYawFeed>());
  EXPECT_TRUE(sources::has_audio_backend(sources::InputUri::Scheme::kSim));
  EXPECT_TRUE(sources::has_video_backend(sources::InputUri::Scheme::kSim));
  EXPECT_TRUE(sources::has_stereo_backend(sources::InputUri::Scheme::kSim));
  clock::ManualClock clock;
  // Through the registry: a missing scene is the live backend's SourceError naming it.
  const fs::path missing = "/nonexistent/dir/registered-scene.yaml";
  try {
    sources::open_video_source(uri(missing), options(Pace::kFast), clock);
    FAIL() << "expected a SourceError";
  } catch (const sources::SourceError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  unregister_live_sources();
  EXPECT_FALSE(sources::has_audio_backend(sources::InputUri::Scheme::kSim));
  EXPECT_FALSE(sources::has_video_backend(sources::InputUri::Scheme::kSim));
  EXPECT_FALSE(sources::has_stereo_backend(sources::InputUri::Scheme::kSim));
}

}  // namespace
}  // namespace sigtrack::sim

// Camera and stereo video of a scene (issue 3): a face lands where the camera model projects it,
// stereo disparity matches f·B/Z, the same seed gives the same bytes, the videos re-open.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "sigtrack/sim/video.hpp"
#include "sigtrack/sources/recording_time.hpp"

namespace sim = sigtrack::sim;
namespace geo = sigtrack::geometry;
namespace fs = std::filesystem;

namespace {

struct PersonSpec {
  double x_m = 3.0, y_m = 2.8;
  std::string looking_away = "[]";
};

// A 6 × 5 m room, the robot at (1, 2.5) looking along +x, one person (ORL subject 1, image 6).
std::string scene_yaml(const PersonSpec& p, const std::string& occluders = "[]",
                       std::uint64_t seed = 7, double duration_s = 2.0) {
  return "duration_s: " + std::to_string(duration_s) + "\nseed: " + std::to_string(seed) + R"(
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
    trajectory: [{t_s: 0.0, x_m: )" +
         std::to_string(p.x_m) + ", y_m: " + std::to_string(p.y_m) + R"(}]
    speaking: []
    looking_away: )" +
         p.looking_away + R"(
    arm_out: []
body_yaw: []
occluders: )" +
         occluders + "\n";
}

sim::Scene make_scene(const PersonSpec& p, const std::string& occluders = "[]",
                      std::uint64_t seed = 7, double duration_s = 2.0) {
  const fs::path data = sim::default_data_dir();
  if (data.empty() || !fs::exists(data / "data/orl_faces/s1/6.pgm")) {
    throw std::runtime_error(
        "ORL faces missing: set SIG_DATA_DIR to the shared folder holding data/orl_faces");
  }
  return sim::load_scene_string(scene_yaml(p, occluders, seed, duration_s), "test-scene",
                                fs::current_path());
}

// The head point in the frame of a camera offset by `offset_y_m` along the body's y axis.
geo::Point3 head_in_camera(const sim::Scene& s, double t_s, double yaw_deg, double offset_y_m = 0) {
  const geo::BodyPose pose{{s.robot.x_m, s.robot.y_m, s.robot.head_height_m}, yaw_deg};
  geo::Point3 p = geo::world_to_body(sim::person_position_at(s.people[0], t_s), pose);
  p.y_m -= offset_y_m;
  return p;
}

cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

struct Match {
  double score = -1;
  cv::Point2d centre;
  double width_px = 0;
};

// The best match of the face image over scales 0.8..1.2 of `expected_width_px` (whole frame).
Match find_face(const cv::Mat& frame_grey, const cv::Mat& face, double expected_width_px) {
  Match best;
  for (double k = 0.80; k <= 1.2001; k += 0.01) {
    const int w = static_cast<int>(std::lround(expected_width_px * k));
    const int h = static_cast<int>(std::lround(w * sim::kFaceAspect));
    cv::Mat templ, result;
    cv::resize(face, templ, {w, h}, 0, 0, cv::INTER_AREA);
    cv::matchTemplate(frame_grey, templ, result, cv::TM_CCOEFF_NORMED);
    double max_val = 0;
    cv::Point loc;
    cv::minMaxLoc(result, nullptr, &max_val, nullptr, &loc);
    if (max_val > best.score) best = {max_val, {loc.x + w / 2.0, loc.y + h / 2.0}, double(w)};
  }
  return best;
}

// The same, searching only a window of ±radius_px around the expected centre.
Match find_face_near(const cv::Mat& frame_grey, const cv::Mat& face, double expected_width_px,
                     const geo::Pixel& centre, int radius_px) {
  const int half_w = int(expected_width_px * 1.2 * 0.5) + radius_px;
  const int half_h = int(expected_width_px * 1.2 * sim::kFaceAspect * 0.5) + radius_px;
  const cv::Rect roi =
      cv::Rect(int(centre.u) - half_w, int(centre.v) - half_h, 2 * half_w, 2 * half_h) &
      cv::Rect(0, 0, frame_grey.cols, frame_grey.rows);
  Match m = find_face(frame_grey(roi), face, expected_width_px);
  m.centre += cv::Point2d(roi.x, roi.y);
  return m;
}

sim::VideoOptions quiet() {
  sim::VideoOptions o;
  o.sensor_noise_sigma = 0.0;
  return o;
}

}  // namespace

TEST(SimVideo, FaceLandsWhereTheCameraModelProjectsIt) {
  // Straight ahead-left at 2 m, and off-centre with the body turned (body azimuth ≈ 10°).
  for (const auto& [spec, yaw] :
       {std::pair{PersonSpec{3.0, 2.8}, 0.0}, std::pair{PersonSpec{2.8, 3.6}, 20.0}}) {
    const sim::Scene scene = make_scene(spec);
    const auto faces = sim::FaceImages::load(scene);
    const cv::Mat frame = sim::render_camera_frame(scene, 0.5, yaw, faces, {});
    const geo::PinholeCamera cam = scene.robot.camera.model();
    const geo::Point3 head = head_in_camera(scene, 0.5, yaw);
    const auto px = cam.project(head);
    ASSERT_TRUE(px && cam.in_view(head));
    const double expected_w = scene.people[0].face_width_m * cam.fx_px() / head.x_m;
    const Match m = find_face(grey(frame), faces.per_person[0][0], expected_w);
    EXPECT_GT(m.score, 0.9) << "the pasted face is the ORL image";
    // 2 px: template positions are whole pixels and the scale search is in 1 % steps.
    EXPECT_NEAR(m.centre.x, px->u, 2.0) << "yaw " << yaw;
    EXPECT_NEAR(m.centre.y, px->v, 2.0) << "yaw " << yaw;
    EXPECT_NEAR(m.width_px, expected_w, 0.1 * expected_w);
  }
}

TEST(SimVideo, LookingAwayShowsNoFace) {
  PersonSpec spec;
  spec.looking_away = "[{start_s: 1.0, end_s: 2.0}]";
  const sim::Scene scene = make_scene(spec);
  const auto faces = sim::FaceImages::load(scene);
  sim::VideoRenderer renderer(scene, faces);
  const geo::PinholeCamera cam = scene.robot.camera.model();
  const geo::Point3 head = head_in_camera(scene, 0, 0);
  const double expected_w = 0.16 * cam.fx_px() / head.x_m;
  const auto px = cam.project(head);
  const cv::Mat& face = faces.per_person[0][0];
  const Match facing =
      find_face_near(grey(renderer.camera_frame(0.5, 0)), face, expected_w, *px, 10);
  const Match away = find_face_near(grey(renderer.camera_frame(1.5, 0)), face, expected_w, *px, 10);
  EXPECT_GT(facing.score, 0.9);
  // Where the face was, nothing resembles it any more (hair and shirt texture match poorly).
  EXPECT_LT(away.score, 0.5);
}

TEST(SimVideo, PersonOutsideTheFieldOfViewIsNotDrawn) {
  // World azimuth 70° from the robot: outside the ±30° view with margin for the body's width.
  const sim::Scene scene = make_scene(PersonSpec{1.0 + 2.0 * 0.342, 2.5 + 2.0 * 0.940});
  ASSERT_FALSE(scene.robot.camera.model().in_view(head_in_camera(scene, 0, 0)));
  sim::Scene empty = scene;
  empty.people.clear();
  const cv::Mat with = sim::render_camera_frame(scene, 0.5, 0, sim::FaceImages::load(scene));
  const cv::Mat without = sim::render_camera_frame(empty, 0.5, 0, sim::FaceImages::load(empty));
  EXPECT_EQ(cv::norm(with, without, cv::NORM_INF), 0.0);
  // Turned towards them (yaw 70°), the same person is drawn.
  const cv::Mat turned = sim::render_camera_frame(scene, 0.5, 70, sim::FaceImages::load(scene));
  const cv::Mat turned_empty =
      sim::render_camera_frame(empty, 0.5, 70, sim::FaceImages::load(empty));
  EXPECT_GT(cv::norm(turned, turned_empty, cv::NORM_L1), 0.0);
}

TEST(SimVideo, GroundTruthDisparityIsFocalTimesBaselineOverDepth) {
  const sim::Scene scene = make_scene(PersonSpec{3.0, 2.8});
  const auto faces = sim::FaceImages::load(scene);
  const sim::StereoFrame pair = sim::render_stereo_pair(scene, 0.5, 0, faces, quiet());
  ASSERT_EQ(pair.disparity.type(), CV_32F);
  const geo::StereoRig rig = scene.robot.stereo_rig();
  const double b = rig.baseline_m();
  // The left camera sits at +B/2 on the body's y axis.
  const geo::Point3 head = head_in_camera(scene, 0.5, 0, b / 2);
  const auto px = rig.camera().project(head);
  ASSERT_TRUE(px);
  const double expected = rig.disparity_px(head.x_m);
  // Head centre and a point on the chest (0.4 m below the head, same depth).
  const auto chest = rig.camera().project({head.x_m, head.y_m, head.z_m - 0.4});
  for (const geo::Pixel& q : {*px, *chest}) {
    EXPECT_NEAR(pair.disparity.at<float>(int(q.v), int(q.u)), expected, 0.5);
  }
  // The far wall (x = 6 m, 5 m ahead) above the person's head, straight ahead.
  const auto wall = rig.camera().project({5.0, 0.0 - b / 2, 0.9});
  ASSERT_TRUE(wall);
  EXPECT_NEAR(pair.disparity.at<float>(int(wall->v), int(wall->u)), rig.disparity_px(5.0), 0.5);
  // The right image holds the same face shifted left by the disparity.
  const double w = 0.16 * rig.camera().fx_px() / head.x_m;
  const Match left = find_face(grey(pair.left), faces.per_person[0][0], w);
  const Match right = find_face(grey(pair.right), faces.per_person[0][0], w);
  // 1 px: two whole-pixel template positions.
  EXPECT_NEAR(left.centre.x - right.centre.x, expected, 1.0);
  EXPECT_NEAR(left.centre.y, right.centre.y, 1.0);
}

TEST(SimVideo, BlockMatchingRecoversThePersonsDisparity) {
  const sim::Scene scene = make_scene(PersonSpec{3.0, 2.8});
  const sim::StereoFrame pair =
      sim::render_stereo_pair(scene, 0.5, 0, sim::FaceImages::load(scene), {});
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(64, 15);
  cv::Mat disp16;
  bm->compute(grey(pair.left), grey(pair.right), disp16);
  const geo::StereoRig rig = scene.robot.stereo_rig();
  const geo::Point3 head = head_in_camera(scene, 0.5, 0, rig.baseline_m() / 2);
  // The torso: 0.3..0.9 m below the head, ±0.15 m across (inside the 0.45 m body).
  const auto tl = rig.camera().project({head.x_m, head.y_m + 0.15, head.z_m - 0.3});
  const auto br = rig.camera().project({head.x_m, head.y_m - 0.15, head.z_m - 0.9});
  std::vector<double> values;
  for (int v = int(tl->v); v < int(br->v); ++v) {
    for (int u = int(tl->u); u < int(br->u); ++u) {
      const short d = disp16.at<short>(v, u);
      if (d > 0) values.push_back(d / 16.0);
    }
  }
  ASSERT_GT(values.size(), 1000u) << "block matching found texture on the body";
  std::nth_element(values.begin(), values.begin() + long(values.size() / 2), values.end());
  // 1 px: StereoBM's sub-pixel estimate on a textured plane, median over the region.
  EXPECT_NEAR(values[values.size() / 2], rig.disparity_px(head.x_m), 1.0);
}

TEST(SimVideo, OccluderInFrontHidesThePerson) {
  // A box 1.0 m ahead, 0.4 m deep, 2 m tall, across the line of sight to the person.
  const sim::Scene scene =
      make_scene(PersonSpec{3.0, 2.8},
                 "[{kind: box, center_m: [2.2, 2.7], size_m: [0.4, 0.6], height_m: 2.0}]");
  const sim::StereoFrame pair =
      sim::render_stereo_pair(scene, 0.5, 0, sim::FaceImages::load(scene), quiet());
  const geo::StereoRig rig = scene.robot.stereo_rig();
  const auto px = rig.camera().project(head_in_camera(scene, 0.5, 0, rig.baseline_m() / 2));
  // The box's front face is at x = 2.0 m, 1.0 m ahead of the camera.
  EXPECT_NEAR(pair.disparity.at<float>(int(px->v), int(px->u)), rig.disparity_px(1.0), 0.5);
}

TEST(SimVideo, SameSeedSameBytesOtherSeedOtherBytes) {
  sim::VideoOptions lit;
  lit.lighting_changes = true;
  const sim::Scene a = make_scene(PersonSpec{}, "[]", 11);
  const sim::Scene c = make_scene(PersonSpec{}, "[]", 12);
  const auto faces = sim::FaceImages::load(a);
  sim::VideoRenderer r1(a, faces, lit), r2(a, faces, lit), r3(c, faces, lit);
  const sim::StereoFrame s1 = r1.stereo_frame(1.3, 5), s2 = r2.stereo_frame(1.3, 5);
  EXPECT_EQ(cv::norm(s1.left, s2.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(s1.right, s2.right, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(r1.camera_frame(1.3, 5), r2.camera_frame(1.3, 5), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(r1.camera_frame(1.3, 5), r3.camera_frame(1.3, 5), cv::NORM_L1), 0.0);
}

TEST(SimVideo, LightingChangesTheBrightnessOverTime) {
  sim::VideoOptions lit = quiet();
  lit.lighting_changes = true;
  lit.lighting_period_s = 4.0;
  const sim::Scene scene = make_scene(PersonSpec{});
  sim::VideoRenderer r(scene, sim::FaceImages::load(scene), lit);
  // Gain 1.25 at t = 1 s, 0.75 at t = 3 s: means differ by about that ratio (saturation aside).
  const double bright = cv::mean(grey(r.camera_frame(1.0, 0)))[0];
  const double dark = cv::mean(grey(r.camera_frame(3.0, 0)))[0];
  EXPECT_GT(bright / dark, 1.4);
}

TEST(SimVideo, VideosReopenWithTheirFrameCountAndSidecars) {
  const sim::Scene scene = make_scene(PersonSpec{}, "[]", 7, 0.5);  // 15 frames
  const auto faces = sim::FaceImages::load(scene);
  const fs::path dir = fs::temp_directory_path() / ("sim_video_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(sim::write_camera_video(scene, faces, dir / "camera.avi"), 15u);
  ASSERT_EQ(sim::write_stereo_videos(scene, faces, dir / "stereo_left.avi",
                                     dir / "stereo_right.avi", dir / "disparity"),
            15u);
  for (const char* name : {"camera.avi", "stereo_left.avi", "stereo_right.avi"}) {
    cv::VideoCapture cap((dir / name).string());
    ASSERT_TRUE(cap.isOpened()) << name;
    int frames = 0;
    cv::Mat f;
    while (cap.read(f)) {
      EXPECT_EQ(f.size(), cv::Size(640, 480));
      ++frames;
    }
    EXPECT_EQ(frames, 15) << name;
    const auto times = sigtrack::sources::read_sidecar(dir / name);
    ASSERT_TRUE(times) << name;
    EXPECT_EQ(times->start_time_ns, 0);
    ASSERT_EQ(times->frame_times_ns.size(), 15u);
    EXPECT_EQ(times->frame_times_ns[1], 33333333);  // 1/30 s, rounded to the nanosecond
  }
  // Ground truth disparity: 16-bit PNG of 16 · disparity, one per frame, and the folder's sidecar.
  const cv::Mat png = cv::imread((dir / "disparity/000003.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16U);
  const sim::StereoFrame truth = sim::VideoRenderer(scene, faces).stereo_frame(3.0 / 30.0, 0.0);
  cv::Mat png_px;
  png.convertTo(png_px, CV_32F, 1.0 / 16.0);
  EXPECT_LE(cv::norm(png_px, truth.disparity, cv::NORM_INF), 1.0 / 32.0 + 1e-4);  // rounding
  const auto disp_times = sigtrack::sources::read_sidecar(dir / "disparity");
  ASSERT_TRUE(disp_times);
  EXPECT_EQ(disp_times->frame_times_ns.size(), 15u);
  fs::remove_all(dir);
}

// sig-face as a program: the database tool (enroll, list, remove), batch mode on a simulated
// scene scored against the scene's truth (issue 5, "Accuracy"), bad input (corrupt database,
// missing camera), and enrolment while the node runs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "child_process.hpp"
#include "scene_cache.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/truth.hpp"
#include "sigtrack/sim/video.hpp"
#include "temp_dir.hpp"
#include "vision_data.hpp"

namespace sigtrack::vision {
namespace {

using namespace std::chrono_literals;
using sigtrack::testing::ChildProcess;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string orl(int s, int i) {
  return (testing::orl_dir() / ("s" + std::to_string(s)) / (std::to_string(i) + ".pgm")).string();
}

// Runs sig-face to the end; returns its exit status.
int run(const std::vector<std::string>& args, const fs::path& dir, const std::string& tag,
        std::string* err = nullptr, std::chrono::seconds timeout = 120s) {
  ChildProcess p("sig-face", args, dir, tag);
  const auto status = p.wait(timeout);
  if (err != nullptr) *err = p.err() + p.out();
  if (!status) ADD_FAILURE() << "sig-face " << tag << " did not finish:\n" << p.err();
  return status.value_or(-1);
}

std::vector<v1::FaceFrame> read_events(const fs::path& path) {
  auto reader = eventlog::open_log_reader(path.string());
  std::vector<v1::FaceFrame> out;
  while (auto rec = reader->next()) {
    if (rec->type != v1::FACE_FRAME) continue;
    const auto msg = eventlog::parse_event(*rec);
    out.push_back(static_cast<const v1::FaceFrame&>(*msg));
  }
  if (reader->error()) ADD_FAILURE() << reader->error()->message();
  return out;
}

TEST(SigFaceTool, EnrollsListsAndRemovesPeople) {
  sigtrack::testing::TempDir dir("sig-face-tool");
  const std::string db = (dir / "faces.db").string();
  std::string log;
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "Ann", orl(1, 1), orl(1, 2), orl(1, 3)},
                dir.path(), "enroll1", &log),
            0)
      << log;
  // A folder: its images in natural order.
  fs::create_directories(dir / "bob");
  for (int i = 1; i <= 4; ++i) fs::copy_file(orl(2, i), dir / "bob" / (std::to_string(i) + ".pgm"));
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "Bob", (dir / "bob").string()}, dir.path(),
                "enroll2", &log),
            0)
      << log;
  ASSERT_EQ(run({"list", "--db", db}, dir.path(), "list", &log), 0) << log;
  EXPECT_THAT(log, HasSubstr("revision 2, 2 people, 7 crops"));
  EXPECT_THAT(log, HasSubstr("Ann\t3"));
  EXPECT_THAT(log, HasSubstr("Bob\t4"));

  // An image without a face is skipped and said so; images without any face are an error.
  cv::imwrite((dir / "wall.png").string(), cv::Mat(120, 100, CV_8UC3, cv::Scalar(90, 120, 60)));
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "Ann", orl(1, 4), (dir / "wall.png").string()},
                dir.path(), "enroll3", &log),
            0);
  EXPECT_THAT(log, HasSubstr("no face found in"));
  EXPECT_THAT(log, HasSubstr("1 images skipped"));
  EXPECT_EQ(run({"enroll", "--db", db, "--name", "Cy", (dir / "wall.png").string()}, dir.path(),
                "enroll4", &log),
            1);
  EXPECT_THAT(log, HasSubstr("nothing was enrolled"));
  EXPECT_EQ(
      run({"enroll", "--db", db, "--name", "unknown", orl(3, 1)}, dir.path(), "enroll5", &log), 2);
  EXPECT_THAT(log, HasSubstr("reserved"));

  ASSERT_EQ(run({"remove", "--db", db, "--name", "Bob"}, dir.path(), "remove", &log), 0) << log;
  EXPECT_EQ(run({"remove", "--db", db, "--name", "Bob"}, dir.path(), "remove2", &log), 1);
  EXPECT_THAT(log, HasSubstr("nobody called 'Bob'"));
  ASSERT_EQ(run({"list", "--db", db}, dir.path(), "list2", &log), 0);
  EXPECT_THAT(log, HasSubstr("revision 4, 1 people, 4 crops"));

  // Faces nobody knows are saved as crops (one a second) and can be enrolled from them. Without
  // a database every face is unknown.
  fs::create_directories(dir / "frames");
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar::all(120));
  cv::Mat face, colour;
  cv::resize(testing::orl_image(9, 6), face, cv::Size(110, 134), 0, 0, cv::INTER_AREA);
  cv::cvtColor(face, colour, cv::COLOR_GRAY2BGR);
  colour.copyTo(frame(cv::Rect(260, 150, 110, 134)));
  for (int i = 0; i < 25; ++i) {
    cv::imwrite((dir / "frames" / (std::to_string(i) + ".png")).string(), frame);
  }
  ASSERT_EQ(run({"--input", (dir / "frames").string(), "--events-out", (dir / "ev.jsonl").string(),
                 "--unknown-dir", (dir / "unknown").string(), "--face.frame_rate_hz", "10",
                 "--node.cycle_ms", "0"},
                dir.path(), "unknown", &log),
            0)
      << log;
  int saved = 0;
  for (const auto& e : fs::directory_iterator(dir / "unknown")) saved += e.is_regular_file();
  EXPECT_EQ(saved, 3) << "2.5 s of frames at 10 Hz: at 0, 1 and 2 s";
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "Dee", "--crops", (dir / "unknown").string()},
                dir.path(), "enroll6", &log),
            0)
      << log;
  EXPECT_THAT(log, HasSubstr("enrolled 3 crops of 'Dee'"));
}

// Two people walk through 0.5-3.2 m in front of the robot; their faces are their held-out ORL
// images (6-10) and their face widths differ (0.15 and 0.17 m) from the nominal one, so distance
// is not read back from the renderer's own number.
constexpr const char* kWalkScene = R"(# sig-face accuracy (tests/vision/app): two people walk
# towards and away from the robot between 0.5 and 3.2 m.
duration_s: 10
seed: 5
room: {size_m: [6.0, 5.0, 2.7], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-60, 60]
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
  - name: near_far
    face_images: [$SIG_DATA_DIR/data/orl_faces/s3/6.pgm, $SIG_DATA_DIR/data/orl_faces/s3/7.pgm,
                  $SIG_DATA_DIR/data/orl_faces/s3/8.pgm]
    voice: [/usr/share/asterisk/sounds/en_US_f_Allison/demo-abouttotry.wav]
    face_width_m: 0.15
    head_height_m: 1.25
    f0_hz: 200
    trajectory:
      - {t_s: 0.0, x_m: 1.5, y_m: 2.6}
      - {t_s: 10.0, x_m: 4.0, y_m: 2.2}
    speaking: []
    looking_away: [{start_s: 6.0, end_s: 6.5}]
    arm_out: []
  - name: far_near
    face_images: [$SIG_DATA_DIR/data/orl_faces/s20/6.pgm, $SIG_DATA_DIR/data/orl_faces/s20/9.pgm]
    voice: [/usr/share/asterisk/sounds/en_US_f_Allison/demo-abouttotry.wav]
    face_width_m: 0.17
    head_height_m: 1.3
    f0_hz: 200
    trajectory:
      - {t_s: 0.0, x_m: 4.1, y_m: 1.6}
      - {t_s: 10.0, x_m: 1.8, y_m: 2.0}
    speaking: []
    looking_away: []
    arm_out: []
body_yaw: []
occluders: []
)";

TEST(SigFaceBatch, SimulatedSceneAgainstItsTruth) {
  const auto render = sigtrack::testing::SceneCache::from_env().render_text(kWalkScene);
  sigtrack::testing::TempDir dir("sig-face-scene");
  const std::string db = (dir / "faces.db").string();
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "near_far", orl(3, 1), orl(3, 2), orl(3, 3),
                 orl(3, 4), orl(3, 5)},
                dir.path(), "enroll1"),
            0);
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "far_near", orl(20, 1), orl(20, 2), orl(20, 3),
                 orl(20, 4), orl(20, 5)},
                dir.path(), "enroll2"),
            0);
  std::string log;
  // Every second frame (15 Hz, twice paper 2's face rate) keeps the test short.
  ASSERT_EQ(run({"--db", db, "--input", (render.dir / "camera.avi").string(), "--events-out",
                 (dir / "faces.jsonl").string(), "--node.cycle_ms", "66"},
                dir.path(), "batch", &log, 300s),
            0)
      << log;
  const auto events = read_events(dir / "faces.jsonl");
  ASSERT_GE(events.size(), 140u) << "one event per processed frame (10 s at 15 Hz)";

  const auto scene =
      sim::load_scene(sigtrack::testing::SceneCache::from_env().scene_text_file(kWalkScene));
  const auto truth = sim::read_truth_jsonl(render.dir / "truth.jsonl");
  const auto camera = scene.robot.camera.model();
  int visible = 0, detected = 0, false_faces = 0, named = 0, near_matched = 0;
  std::vector<double> az_err, dist_err;
  for (const auto& ev : events) {
    const double t = static_cast<double>(ev.header().capture_time_ns()) / 1e9;
    const auto& tr = truth[std::min<std::size_t>(truth.size() - 1,
                                                 static_cast<std::size_t>(std::lround(t / 0.01)))];
    std::vector<bool> used(static_cast<std::size_t>(ev.faces_size()), false);
    for (std::size_t k = 0; k < tr.people.size(); ++k) {
      const auto& p = tr.people[k];
      if (!p.in_view) continue;
      // The face's rectangle in the image, from the truth (head point, face size).
      const double az = geometry::deg_to_rad(p.body_azimuth_deg);
      const geometry::Point3 head{p.distance_m * std::cos(az), p.distance_m * std::sin(az),
                                  p.distance_m * std::tan(geometry::deg_to_rad(p.elevation_deg))};
      const auto px = camera.project(head);
      if (!px) continue;
      const double w = camera.projected_size_px(scene.people[k].face_width_m, head.x_m);
      const double h = w * sim::kFaceAspect;
      const cv::Rect2d face(px->u - w / 2, px->v - h / 2, w, h);
      const bool whole = face.x >= 0 && face.y >= 0 && face.x + w <= camera.width_px() &&
                         face.y + h <= camera.height_px();
      const bool counted = p.face_visible && whole && p.distance_m >= 0.5 && p.distance_m <= 3.0;
      const cv::Rect2d zone(face.x - 0.25 * w, face.y - 0.25 * h, 1.5 * w, 1.5 * h);
      int match = -1;
      for (int j = 0; j < ev.faces_size(); ++j) {
        const auto& b = ev.faces(j).box();
        const cv::Point2d c(b.x_px() + b.width_px() / 2.0, b.y_px() + b.height_px() / 2.0);
        if (!used[static_cast<std::size_t>(j)] && zone.contains(c)) {
          match = j;
          break;
        }
      }
      if (match >= 0) used[static_cast<std::size_t>(match)] = true;
      if (!counted) continue;
      ++visible;
      if (match < 0) continue;
      ++detected;
      const auto& f = ev.faces(match);
      az_err.push_back(std::abs(f.azimuth_deg() - p.body_azimuth_deg));
      dist_err.push_back(std::abs(f.distance_m() - p.distance_m) / p.distance_m);
      if (p.distance_m <= 2.0) {
        ++near_matched;
        named += f.ids_size() > 0 && f.ids(0).name() == p.name;
      }
    }
    for (bool u : used) false_faces += !u;
  }
  std::sort(az_err.begin(), az_err.end());
  std::sort(dist_err.begin(), dist_err.end());
  ASSERT_FALSE(az_err.empty());
  const auto q = [](const std::vector<double>& v, double f) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size())))];
  };
  const auto within15 =
      std::count_if(dist_err.begin(), dist_err.end(), [](double e) { return e <= 0.15; });
  std::printf(
      "simulated scene, %zu frames: %d/%d visible frontal faces at 0.5-3 m detected, %d false "
      "faces; azimuth error p50 %.2f p95 %.2f max %.2f deg; distance error p50 %.1f p95 %.1f max "
      "%.1f %% (%zu of %zu within 15 %%); nearest ID right for %d/%d faces within 2 m\n",
      events.size(), detected, visible, false_faces, q(az_err, 0.5), q(az_err, 0.95), az_err.back(),
      100 * q(dist_err, 0.5), 100 * q(dist_err, 0.95), 100 * dist_err.back(),
      static_cast<std::size_t>(within15), dist_err.size(), named, near_matched);
  // Issue 5: >= 95 % detected, <= 1 false face per 100 frames, azimuth within 2 deg.
  EXPECT_GE(detected, visible * 95 / 100);
  EXPECT_LE(false_faces, static_cast<int>(events.size()) / 100);
  EXPECT_LE(az_err.back(), 2.0);
  // Distance within 15 %: the two people's faces are 6 % off the nominal size, and YuNet's box
  // height varies by 3-4 % frame to frame at these sizes, so a rare frame lands just outside;
  // 99 % of them within.
  EXPECT_GE(within15, static_cast<long>(dist_err.size() * 99 / 100));
  EXPECT_LT(q(dist_err, 0.5), 0.10);
  // Identification of the held-out faces in rendered video (not an issue figure; ours): two
  // people, so chance is 50 %; the rendered faces are resampled, noisy and, beyond 1.5 m, under
  // 40 px wide (measured: about 80 % right).
  EXPECT_GE(named, near_matched * 7 / 10);
}

TEST(SigFaceBatch, ACorruptDatabaseIsAClearError) {
  sigtrack::testing::TempDir dir("sig-face-corrupt");
  dir.write("faces.db", "SIGFACDB this is not a database");
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar::all(100));
  fs::create_directories(dir / "frames");
  cv::imwrite((dir / "frames" / "0.png").string(), frame);
  std::string log;
  EXPECT_EQ(run({"--db", (dir / "faces.db").string(), "--input", (dir / "frames").string(),
                 "--events-out", (dir / "ev.jsonl").string()},
                dir.path(), "corrupt", &log),
            1);
  EXPECT_THAT(log, HasSubstr("faces.db"));
  EXPECT_THAT(log, HasSubstr("damaged"));
  // A missing camera in batch mode: there is nothing to wait for.
  EXPECT_EQ(run({"--input", "camera:57", "--events-out", (dir / "ev.jsonl").string()}, dir.path(),
                "camera", &log),
            1);
  EXPECT_THAT(log, HasSubstr("no camera at /dev/video57"));
}

TEST(SigFaceNode, KeepsRunningWithACorruptDatabaseAndNoCamera) {
  sigtrack::testing::TempDir dir("sig-face-node");
  dir.write("faces.db", "not a face database at all");
  const auto port = sigtrack::testing::free_port();
  ChildProcess node("sig-face",
                    {"--input", "camera:57", "--db", (dir / "faces.db").string(), "--listen",
                     "127.0.0.1:" + std::to_string(port)},
                    dir.path(), "node");
  // It says what is wrong with the database, then keeps trying the camera with back-off.
  EXPECT_TRUE(node.wait_for_log("not a face database", 20s)) << node.err();
  EXPECT_TRUE(node.wait_for_log("retrying in 400 ms", 20s)) << node.err();
  EXPECT_FALSE(node.wait(100ms).has_value()) << "the node stopped:\n" << node.err();
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(20s), 0) << node.err();
}

TEST(SigFaceNode, LearnsPeopleEnrolledWhileItRuns) {
  sigtrack::testing::TempDir dir("sig-face-online");
  // 8 s of a held-out face of s3 in a frame, played at 10 frames a second.
  cv::setRNGSeed(5);
  cv::Mat frame(480, 640, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(70), cv::Scalar::all(190));
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), 5.0);
  cv::Mat face, colour;
  cv::resize(testing::orl_image(3, 6), face, cv::Size(110, 134), 0, 0, cv::INTER_AREA);
  cv::cvtColor(face, colour, cv::COLOR_GRAY2BGR);
  colour.copyTo(frame(cv::Rect(260, 150, 110, 134)));
  fs::create_directories(dir / "frames");
  for (int i = 0; i < 80; ++i) {
    cv::imwrite((dir / "frames" / (std::to_string(i) + ".png")).string(), frame);
  }
  const std::string db = (dir / "faces.db").string();
  const auto port = sigtrack::testing::free_port();
  const std::string endpoint = "127.0.0.1:" + std::to_string(port);
  ChildProcess node("sig-face",
                    {"--input", "images:" + (dir / "frames").string(), "--pace", "realtime", "--db",
                     db, "--listen", endpoint, "--node.cycle_ms", "0", "--face.frame_rate_hz", "10",
                     "--face.database.poll_interval_ms", "200"},
                    dir.path(), "node");
  ChildProcess bag("sig-bag",
                   {"record", "--endpoint", endpoint, "--out", (dir / "rec.jsonl").string(),
                    "--topics", "face", "--flush-interval", "0.1"},
                   dir.path(), "bag");
  ASSERT_TRUE(node.wait_for_log("does not exist", 20s)) << node.err();
  // Once events flow, enrol s3 and s7 (their images 1-5) with the tool.
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline &&
         sigtrack::testing::read_file(dir / "rec.jsonl").find("face_frame") == std::string::npos) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "s3", orl(3, 1), orl(3, 2), orl(3, 3), orl(3, 4),
                 orl(3, 5)},
                dir.path(), "enroll1"),
            0);
  ASSERT_EQ(run({"enroll", "--db", db, "--name", "s7", orl(7, 1), orl(7, 2), orl(7, 3), orl(7, 4),
                 orl(7, 5)},
                dir.path(), "enroll2"),
            0);
  ASSERT_EQ(node.wait(60s), 0) << node.err();
  EXPECT_THAT(node.err(), HasSubstr("learnt online"));
  std::this_thread::sleep_for(300ms);  // the recorder's last flush (every 0.1 s)
  bag.signal(SIGINT);
  ASSERT_TRUE(bag.wait(20s).has_value());
  const auto events = read_events(dir / "rec.jsonl");
  ASSERT_GE(events.size(), 20u);
  int before = 0, after_named = 0, after = 0;
  for (const auto& ev : events) {
    ASSERT_EQ(ev.faces_size(), 1) << "frame " << ev.frame_index();
    if (ev.registered_faces() == 0) {
      ++before;
      EXPECT_TRUE(ev.faces(0).unknown());
    } else if (ev.registered_faces() == 2) {
      ++after;
      after_named += ev.faces(0).ids(0).name() == "s3";
    }
  }
  EXPECT_GT(before, 0) << "events before the enrolment";
  EXPECT_GT(after, 0) << "events after it";
  EXPECT_EQ(after_named, after) << "the held-out face of s3 is nearest s3 once enrolled";
}

}  // namespace
}  // namespace sigtrack::vision

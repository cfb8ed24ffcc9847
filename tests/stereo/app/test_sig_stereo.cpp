// sig-stereo as a real process (issue 7): batch mode on a pair of videos rendered by the simulator
// (one StereoFrame per pair, stamped with the pair's capture time, the person where the scene
// says), the sim: live source, node mode publishing StereoFrame over TCP (recorded by sig-bag),
// `calibrate` on OpenCV's chessboard pairs, and bad input refused with clear messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "../support/opencv_data.hpp"
#include "../support/stereo_scenes.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/stereo/calibration.hpp"

namespace sigtrack::stereo {
namespace {

using namespace std::chrono_literals;
using sigtrack::testing::ChildProcess;
using sigtrack::testing::TempDir;
using ::testing::HasSubstr;

// Far above what a refusal or a 10-pair run costs (well under a few seconds) and below ctest's
// timeout: a hang fails here.
constexpr auto kDeadline = 60s;

struct Outcome {
  std::optional<int> exit_code;
  std::string out, err;
};

Outcome run(const TempDir& dir, const std::string& tag, const std::vector<std::string>& args) {
  ChildProcess p("sig-stereo", args, dir.path(), tag);
  Outcome o;
  o.exit_code = p.wait(kDeadline);
  o.out = p.out();
  o.err = p.err();
  return o;
}

std::vector<v1::StereoFrame> read_frames(const std::filesystem::path& log) {
  std::vector<v1::StereoFrame> frames;
  auto reader = eventlog::open_log_reader(log.string());
  while (auto r = reader->next()) {
    EXPECT_EQ(r->type, v1::STEREO_FRAME);
    auto m = eventlog::parse_event(*r);
    frames.push_back(static_cast<const v1::StereoFrame&>(*m));
  }
  EXPECT_FALSE(reader->error().has_value());
  return frames;
}

// 1 s at 10 frames/s, one person 2 m away at 5° to the left.
struct RenderedScene {
  sim::Scene scene;
  std::filesystem::path scene_file, left, right;
};

RenderedScene render_videos(const TempDir& dir, double duration_s = 1.0) {
  RenderedScene r;
  const std::vector<testing::PersonAt> people = {{2.0, 5.0}};
  r.scene = testing::make_scene(people, 31, duration_s);
  r.scene_file = dir.write("scene.yaml", testing::scene_yaml(people, 31, duration_s, 0.12));
  r.left = dir / "left.avi";
  r.right = dir / "right.avi";
  sim::write_stereo_videos(r.scene, sim::FaceImages::load(r.scene), r.left, r.right, {});
  return r;
}

// The tolerances (5 % of the distance, 2° of azimuth); MJPG's compression of the videos
// costs a little texture, not that much.
void expect_person(const v1::StereoFrame& f, const sim::PersonTruth& truth) {
  ASSERT_EQ(f.objects_size(), 1) << f.DebugString();
  EXPECT_NEAR(f.objects(0).distance_m(), truth.distance_m, 0.05 * truth.distance_m);
  EXPECT_NEAR(f.objects(0).azimuth_deg(), truth.body_azimuth_deg, 2.0);
}

TEST(SigStereo, BatchModeWritesOneFramePerPairStampedWithItsCaptureTime) {
  TempDir dir("sig-stereo");
  const auto r = render_videos(dir);
  const auto out = dir / "stereo.jsonl";
  const auto o = run(dir, "batch",
                     {"--input", "pair:" + r.left.string() + "," + r.right.string(), "--events-out",
                      out.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto frames = read_frames(out);
  ASSERT_EQ(frames.size(), 10U);  // 1 s at 10 frames/s
  const auto truth = testing::truth_of(r.scene, 0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    EXPECT_EQ(f.header().node(), "stereo");
    EXPECT_EQ(f.header().sequence(), k + 1);
    EXPECT_EQ(f.frame_index(), k);
    // The sidecar's frame times: k / 10 s from 0 (offline time base), to the nanosecond.
    EXPECT_EQ(f.header().capture_time_ns(), static_cast<std::int64_t>(k) * 100'000'000);
    EXPECT_EQ(f.image_width_px(), 640U);
    EXPECT_GT(f.valid_fraction(), 0.5);
    expect_person(f, truth);
  }
}

TEST(SigStereo, SimulatorInputUsesTheScenesCameras) {
  TempDir dir("sig-stereo");
  const auto r = render_videos(dir);
  const auto out = dir / "sim.siglog";
  const auto o = run(dir, "sim",
                     {"--input", "sim:" + r.scene_file.string(), "--events-out", out.string(),
                      "--max-pairs", "4"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("rig of the scene"));
  const auto frames = read_frames(out);
  ASSERT_EQ(frames.size(), 4U);
  for (const auto& f : frames) expect_person(f, testing::truth_of(r.scene, 0));
}

TEST(SigStereo, NodeModePublishesStereoFrames) {
  TempDir dir("sig-stereo");
  const auto r = render_videos(dir, 3.0);
  const auto port = sigtrack::testing::free_port();
  const std::string endpoint = "127.0.0.1:" + std::to_string(port);
  ChildProcess node("sig-stereo", {"--input", "sim:" + r.scene_file.string(), "--listen", endpoint},
                    dir.path(), "node");
  const auto log = dir / "rec.siglog";
  ChildProcess rec("sig-bag",
                   {"record", "--endpoint", endpoint, "--out", log.string(), "--topics", "stereo",
                    "--flush-interval", "0.1"},
                   dir.path(), "rec");
  // The scene lasts 3 s at 10 frames/s; the recorder may join a little late.
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  std::size_t got = 0;
  while (std::chrono::steady_clock::now() < deadline && got < 5) {
    std::this_thread::sleep_for(100ms);  // polling a file being written, not a fixed wait
    try {
      auto reader = eventlog::open_log_reader(log.string());
      got = 0;
      while (reader->next()) ++got;
    } catch (const std::exception&) {
    }
  }
  EXPECT_EQ(node.wait(30s), 0) << node.err();  // ends with the scene
  rec.signal(SIGINT);
  ASSERT_EQ(rec.wait(10s), 0) << rec.err();
  const auto frames = read_frames(log);
  ASSERT_GE(frames.size(), 5U) << node.err() << rec.err();
  for (const auto& f : frames) {
    EXPECT_EQ(f.header().node(), "stereo");
    expect_person(f, testing::truth_of(r.scene, 0));
  }
}

TEST(SigStereo, CalibrateOnOpenCVsChessboardsPrintsRmsBelowOnePixel) {
  TempDir dir("sig-stereo");
  // An image list in OpenCV's format naming the sample files (unpacked if Debian gzipped them).
  std::string list = "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n";
  for (const char* n :
       {"01", "02", "03", "04", "05", "06", "07", "08", "09", "11", "12", "13", "14"}) {
    list += "\"" + testing::opencv_data_file(std::string("left") + n + ".jpg").string() + "\"\n";
    list += "\"" + testing::opencv_data_file(std::string("right") + n + ".jpg").string() + "\"\n";
  }
  list += "</imagelist>\n</opencv_storage>\n";
  const auto list_file = dir.write("list.xml", list);
  const auto cal = dir / "rig.yaml";
  const auto o =
      run(dir, "calibrate", {"calibrate", "--list", list_file.string(), "--out", cal.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto rms = sigtrack::testing::field(o.out, "rms_reprojection_px");
  ASSERT_TRUE(rms.has_value()) << o.out;
  EXPECT_GT(std::stod(*rms), 0.0);
  EXPECT_LT(std::stod(*rms), 1.0);
  EXPECT_EQ(sigtrack::testing::field(o.out, "pairs_used"), "13");
  const auto c = read_calibration_file(cal);
  EXPECT_EQ(c.model, CalibrationModel::kChessboard);
  EXPECT_NEAR(c.rms_reprojection_px, std::stod(*rms), 1e-4);
}

TEST(SigStereoBadInput, PairsOfDifferentSizesAreRefusedNamingBothSizes) {
  TempDir dir("sig-stereo");
  std::filesystem::create_directories(dir / "l");
  std::filesystem::create_directories(dir / "r");
  for (int i = 0; i < 2; ++i) {
    cv::imwrite((dir / "l" / (std::to_string(i) + ".png")).string(),
                cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
    cv::imwrite((dir / "r" / (std::to_string(i) + ".png")).string(),
                cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90)));
  }
  const auto o = run(dir, "sizes",
                     {"--input", "pair:" + (dir / "l").string() + "," + (dir / "r").string(),
                      "--events-out", (dir / "x.jsonl").string()});
  ASSERT_TRUE(o.exit_code.has_value());
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("640x480")) << o.err;
  EXPECT_THAT(o.err, HasSubstr("320x240")) << o.err;
}

TEST(SigStereoBadInput, AMissingCalibrationFileIsNamed) {
  TempDir dir("sig-stereo");
  const auto r = render_videos(dir);
  const auto missing = dir / "no" / "rig.yaml";
  const auto o =
      run(dir, "nocal",
          {"--input", "pair:" + r.left.string() + "," + r.right.string(), "--events-out",
           (dir / "x.jsonl").string(), "--stereo.rig.calibration_file", missing.string()});
  ASSERT_TRUE(o.exit_code.has_value());
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr(missing.string())) << o.err;
  EXPECT_THAT(o.err, HasSubstr("does not exist")) << o.err;
}

TEST(SigStereoBadInput, ACalibrationForAnotherImageSizeIsRefused) {
  TempDir dir("sig-stereo");
  const auto r = render_videos(dir);
  write_calibration_file(dir / "small.yaml", ideal_calibration({320, 240}, 60.0, 0.12));
  const auto o = run(
      dir, "calsize",
      {"--input", "pair:" + r.left.string() + "," + r.right.string(), "--events-out",
       (dir / "x.jsonl").string(), "--stereo.rig.calibration_file", (dir / "small.yaml").string()});
  ASSERT_TRUE(o.exit_code.has_value());
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("640x480")) << o.err;
  EXPECT_THAT(o.err, HasSubstr("320x240")) << o.err;
}

TEST(SigStereoBadInput, AnUnreadableFrameIsNamedAndWhatCameBeforeIsKept) {
  TempDir dir("sig-stereo");
  const auto scene = testing::make_scene({{2.0, 0.0}});
  const auto pair = testing::render(scene);
  std::filesystem::create_directories(dir / "l");
  std::filesystem::create_directories(dir / "r");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir / "l" / (std::to_string(i) + ".png")).string(), pair.left);
    cv::imwrite((dir / "r" / (std::to_string(i) + ".png")).string(), pair.right);
  }
  dir.write("l/1.png", "not a PNG at all\n");
  const auto out = dir / "x.jsonl";
  const auto o = run(dir, "corrupt",
                     {"--input", "pair:" + (dir / "l").string() + "," + (dir / "r").string(),
                      "--events-out", out.string()});
  ASSERT_TRUE(o.exit_code.has_value());
  EXPECT_NE(*o.exit_code, 0);
  EXPECT_THAT(o.err, HasSubstr("1.png")) << o.err;
  const auto frames = read_frames(out);
  ASSERT_EQ(frames.size(), 1U);  // pair 0, before the bad frame
  expect_person(frames[0], testing::truth_of(scene, 0));
}

TEST(SigStereoBadInput, NoInputAndHelp) {
  TempDir dir("sig-stereo");
  const auto o = run(dir, "noinput", {"--events-out", (dir / "x.jsonl").string()});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_THAT(o.err, HasSubstr("no input")) << o.err;
  const auto h = run(dir, "help", {"--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_THAT(h.out, HasSubstr("calibrate"));
  // A typo in a parameter is a configuration error naming it.
  const auto typo = run(dir, "typo", {"--stereo.segments.similar_pix", "2"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.err, HasSubstr("similar_pix")) << typo.err;
}

}  // namespace
}  // namespace sigtrack::stereo

// sig-viewer offline: a recorded event log in, a PNG per time step and a video out, no node
// running (issue 10, "Outputs"). Also --help and configuration errors with file:line:key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "../render/pixels.hpp"
#include "demo_log.hpp"
#include "sigtrack/viewer/viewer_config.hpp"

namespace sigtrack::viewer {
namespace {

namespace fs = std::filesystem;
using sigtrack::testing::ChildProcess;
using sigtrack::testing::TempDir;
using namespace std::chrono_literals;

std::vector<fs::path> pngs(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

fs::path source_dir() { return std::getenv("SIGTRACK_SOURCE_DIR"); }

// The default config's picture: radar 480 + stream chart 720 wide, 480 + status 150 high.
constexpr int kWidth = 480 + 720;
constexpr int kHeight = 480 + 150;

TEST(ViewerOffline, JsonlLogToPngPerStepAndMp4) {
  TempDir dir("viewer-offline");
  test::DemoScenario sc;  // 2 s, events every 100 ms from 0 to 2 s
  test::write_demo_log((dir / "run.jsonl").string(), sc);
  ChildProcess p("sig-viewer",
                 {"--input", (dir / "run.jsonl").string(), "--png-dir", (dir / "png").string(),
                  "--video", (dir / "run.mp4").string()},
                 dir.path(), "viewer");
  ASSERT_EQ(p.wait(60s), 0) << p.err();
  // 10 frames per second of log time, from the first event (0 s) to the last (2 s): 21 steps.
  const auto files = pngs(dir / "png");
  EXPECT_EQ(files.size(), 21u) << p.err();
  fs::path video = dir / "run.mp4";
  if (!fs::exists(video)) video = dir / "run.avi";  // the documented fallback
  cv::VideoCapture cap(video.string());
  ASSERT_TRUE(cap.isOpened()) << video << "\n" << p.err();
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) {
    EXPECT_EQ(f.cols, kWidth);
    EXPECT_EQ(f.rows, kHeight);
    ++frames;
  }
  EXPECT_EQ(frames, 21);
  EXPECT_NE(p.err().find("rendered 21 frames"), std::string::npos) << p.err();

  // The last picture (t = 2 s): B talks at -50° (world): its sound sector is dark on the radar;
  // the mirror direction +50° is not.
  const cv::Mat last = cv::imread(files.back().string());
  ASSERT_EQ(last.cols, kWidth);
  RadarStyle radar;  // the shipped config keeps the struct's defaults for the radar geometry
  const auto b = last.at<cv::Vec3b>(test::radar_pixel(radar, sc.b_deg, 0.6));
  const auto mirror = last.at<cv::Vec3b>(test::radar_pixel(radar, -sc.b_deg, 0.6));
  EXPECT_LT(test::luminance(b), 100.0);
  EXPECT_GT(test::luminance(mirror), 180.0);
}

TEST(ViewerOffline, SiglogToAviWithPngInterval) {
  TempDir dir("viewer-offline");
  test::write_demo_log((dir / "run.siglog").string());
  ChildProcess p(
      "sig-viewer",
      {"--input", "log:" + (dir / "run.siglog").string(), "--png-dir", (dir / "png").string(),
       "--png-every", "500", "--video", (dir / "run.avi").string()},
      dir.path(), "viewer");
  ASSERT_EQ(p.wait(60s), 0) << p.err();
  // PNGs at 0, 0.5, 1, 1.5 and 2 s of log time.
  EXPECT_EQ(pngs(dir / "png").size(), 5u);
  cv::VideoCapture cap((dir / "run.avi").string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 21);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), kWidth);
}

TEST(ViewerOffline, Help) {
  TempDir dir("viewer-help");
  ChildProcess p("sig-viewer", {"--help"}, dir.path(), "viewer");
  ASSERT_EQ(p.wait(20s), 0);
  for (const char* flag : {"--input", "--png-dir", "--png-every", "--video", "--config"})
    EXPECT_NE(p.out().find(flag), std::string::npos) << flag << "\n" << p.out();
}

TEST(ViewerOffline, ConfigErrorNamesFileLineAndKey) {
  TempDir dir("viewer-config");
  test::write_demo_log((dir / "run.jsonl").string());
  // The shipped file with one colour broken; find its line by hand.
  std::ifstream in(source_dir() / "config/viewer.yaml");
  std::string text, line;
  int number = 0, bad_line = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find("    focus: ") == 0) {
      line = "    focus: 'not-a-colour'";
      bad_line = number;
    }
    text += line + "\n";
  }
  ASSERT_GT(bad_line, 0);
  const auto cfg = dir.write("viewer.yaml", text);
  // node.deployment is relative to the file's folder: the error must come before it is needed.
  ChildProcess p("sig-viewer",
                 {"--config", cfg.string(), "--input", (dir / "run.jsonl").string(), "--png-dir",
                  (dir / "png").string()},
                 dir.path(), "viewer");
  ASSERT_EQ(p.wait(20s), 2) << p.err();
  EXPECT_NE(p.err().find("viewer.yaml:" + std::to_string(bad_line)), std::string::npos) << p.err();
  EXPECT_NE(p.err().find("viewer.colours.focus"), std::string::npos) << p.err();
  EXPECT_TRUE(pngs(dir / "png").empty());

  ChildProcess o("sig-viewer",
                 {"--input", (dir / "run.jsonl").string(), "--viewer.radar.size_px", "big"},
                 dir.path(), "override");
  ASSERT_EQ(o.wait(20s), 2) << o.err();
  EXPECT_NE(o.err().find("viewer.radar.size_px"), std::string::npos) << o.err();
}

TEST(ViewerOffline, MissingLogIsAClearError) {
  TempDir dir("viewer-missing");
  ChildProcess p("sig-viewer", {"--input", (dir / "nope.jsonl").string()}, dir.path(), "viewer");
  const auto rc = p.wait(20s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_NE(*rc, 0);
  EXPECT_NE(p.err().find("nope.jsonl"), std::string::npos) << p.err();
}

}  // namespace
}  // namespace sigtrack::viewer

// Video and PNG outputs: the files open again with OpenCV and hold what was written.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "../../support/temp_dir.hpp"
#include "sigtrack/viewer/outputs.hpp"

namespace sigtrack::viewer {
namespace {

using sigtrack::testing::TempDir;

cv::Mat frame(int i) {
  // A frame whose left half brightness encodes its index (survives lossy codecs: ±8 levels).
  cv::Mat f(240, 320, CV_8UC3, cv::Scalar(255, 255, 255));
  f(cv::Rect(0, 0, 160, 240)).setTo(cv::Scalar::all(20 * i));
  return f;
}

int count_frames(const std::string& path, std::vector<double>* left_means = nullptr) {
  cv::VideoCapture cap(path);
  if (!cap.isOpened()) return -1;
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) {
    if (left_means) left_means->push_back(cv::mean(f(cv::Rect(20, 20, 120, 200)))[0]);
    ++n;
  }
  return n;
}

// Debian 12's OpenCV 4.6 writes .mp4 with FOURCC mp4v (FFmpeg's MPEG-4 part 2 encoder).
TEST(VideoOutput, Mp4WithMp4vOpensAgainWithEveryFrame) {
  TempDir dir("viewer-video");
  const auto path = dir / "run.mp4";
  VideoOutput v(path, 10, {320, 240}, "mp4v", "MJPG");
  EXPECT_EQ(v.path(), path) << v.note();
  EXPECT_TRUE(v.note().empty()) << v.note();
  for (int i = 0; i < 12; ++i) v.write(frame(i));
  v.close();
  std::vector<double> means;
  EXPECT_EQ(count_frames(v.path().string(), &means), 12);
  ASSERT_EQ(means.size(), 12u);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(means[static_cast<std::size_t>(i)], 20.0 * i, 8.0) << i;
}

TEST(VideoOutput, AviTakesMjpg) {
  TempDir dir("viewer-video");
  VideoOutput v(dir / "run.avi", 10, {320, 240}, "mp4v", "MJPG");
  EXPECT_EQ(v.fourcc(), "MJPG");
  for (int i = 0; i < 5; ++i) v.write(frame(i));
  v.close();
  cv::VideoCapture cap((dir / "run.avi").string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 5);
}

TEST(VideoOutput, UnknownCodecFallsBackToMjpgAviWithANote) {
  TempDir dir("viewer-video");
  // "zzzz" names no encoder: the writer must fall back, say so, and still write every frame.
  VideoOutput v(dir / "run.mp4", 10, {320, 240}, "zzzz", "MJPG");
  EXPECT_EQ(v.path(), dir / "run.avi");
  EXPECT_EQ(v.fourcc(), "MJPG");
  EXPECT_NE(v.note().find("zzzz"), std::string::npos) << v.note();
  for (int i = 0; i < 4; ++i) v.write(frame(i));
  v.close();
  EXPECT_EQ(count_frames(v.path().string()), 4);
}

TEST(VideoOutput, OtherSizedFramesAreResized) {
  TempDir dir("viewer-video");
  VideoOutput v(dir / "run.avi", 10, {320, 240}, "mp4v", "MJPG");
  v.write(cv::Mat(100, 100, CV_8UC3, cv::Scalar::all(0)));
  v.close();
  cv::VideoCapture cap((dir / "run.avi").string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
  EXPECT_EQ(v.frames(), 1u);
}

TEST(PngWriter, NumberedFilesRoundTrip) {
  TempDir dir("viewer-png");
  PngWriter w(dir / "sub" / "png", "shot");
  const auto a = w.write(frame(3));
  const auto b = w.write(frame(5));
  EXPECT_EQ(a.filename(), "shot-000000.png");
  EXPECT_EQ(b.filename(), "shot-000001.png");
  const auto back = cv::imread(b.string());
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.at<cv::Vec3b>(10, 10), cv::Vec3b(100, 100, 100));  // PNG is lossless
  EXPECT_EQ(w.written(), 2u);
  EXPECT_TRUE(std::filesystem::exists(w.write_as(frame(0), "final.png")));
}

TEST(PngWriter, UnwritableFolderIsAClearError) {
  TempDir dir("viewer-png");
  dir.write("file", "x");
  PngWriter w(dir / "file" / "png");
  try {
    w.write(frame(0));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigtrack::viewer

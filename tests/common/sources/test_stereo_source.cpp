#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/stereo_source.hpp"
#include "source_test_support.hpp"

namespace sigtrack::sources {
namespace {

using testing::have_debian_file;
using testing::TempDir;
using testing::throws_with;

// Copies opencv-doc's files `names` into a new folder `dir/side`; returns the folder.
std::filesystem::path copy_side(const TempDir& dir, const std::string& side,
                                const std::vector<std::string>& names) {
  const auto folder = dir / side;
  std::filesystem::create_directory(folder);
  for (const auto& name : names) {
    const auto from = testing::kOpencvData / name;
    EXPECT_TRUE(have_debian_file(from, "opencv-doc"));
    std::filesystem::copy_file(from, folder / name);
  }
  return folder;
}

std::vector<std::string> numbered(const std::string& prefix, int count) {
  std::vector<std::string> names;
  for (int i = 1; i <= count; ++i) names.push_back(prefix + "0" + std::to_string(i) + ".jpg");
  return names;
}

std::unique_ptr<StereoSource> open_pair(const std::filesystem::path& left,
                                        const std::filesystem::path& right, clock::Clock& clock,
                                        StereoSourceOptions options = {}) {
  return open_stereo_source(parse_input_uri("pair:" + left.string() + "," + right.string()),
                            options, clock);
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(PairSource, ChessboardFoldersPairByIndex) {
  TempDir dir;
  const auto left = copy_side(dir, "L", numbered("left", 5));
  const auto right = copy_side(dir, "R", numbered("right", 5));
  ASSERT_FALSE(::testing::Test::HasFailure());
  clock::ManualClock clock;
  const auto source = open_pair(left, right, clock);
  EXPECT_EQ(source->size(), cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(source->fps(), kDefaultImageFolderFps);

  for (int i = 0; i < 5; ++i) {
    const auto pair = source->read();
    ASSERT_TRUE(pair);
    EXPECT_EQ(pair->index, static_cast<std::uint64_t>(i));
    EXPECT_EQ(pair->capture_time_ns, i * 100 * clock::kNanosPerMilli);  // 10 fps
    const auto n = std::to_string(i + 1);
    EXPECT_TRUE(same_pixels(pair->left, cv::imread((left / ("left0" + n + ".jpg")).string())));
    EXPECT_TRUE(same_pixels(pair->right, cv::imread((right / ("right0" + n + ".jpg")).string())));
    EXPECT_FALSE(same_pixels(pair->left, pair->right)) << "the two cameras see differently";
  }
  EXPECT_FALSE(source->read());
}

// Writes, for each pair i, one frame with the left image beside the right one (what a
// side-by-side stereo camera delivers), as lossless PNG so the halves can be compared exactly.
std::filesystem::path side_by_side_folder(const TempDir& dir, int count) {
  const auto folder = dir / "sbs";
  std::filesystem::create_directory(folder);
  for (int i = 1; i <= count; ++i) {
    const auto n = std::to_string(i);
    const cv::Mat left = cv::imread((testing::kOpencvData / ("left0" + n + ".jpg")).string());
    const cv::Mat right = cv::imread((testing::kOpencvData / ("right0" + n + ".jpg")).string());
    EXPECT_FALSE(left.empty() || right.empty()) << "opencv-doc's left/right images are missing";
    cv::Mat both;
    cv::hconcat(left, right, both);
    cv::imwrite((folder / ("frame" + n + ".png")).string(), both);
  }
  return folder;
}

TEST(SideBySideSource, SplitsEachFrameIntoItsLeftAndRightHalves) {
  TempDir dir;
  const auto folder = side_by_side_folder(dir, 3);
  ASSERT_FALSE(::testing::Test::HasFailure());
  clock::ManualClock clock;
  const auto source = open_stereo_source(parse_input_uri("sbs:" + folder.string()), {}, clock);
  EXPECT_EQ(source->size(), cv::Size(640, 480));  // each half of a 1280x480 frame
  EXPECT_DOUBLE_EQ(source->fps(), kDefaultImageFolderFps);
  for (int i = 0; i < 3; ++i) {
    const auto pair = source->read();
    ASSERT_TRUE(pair);
    EXPECT_EQ(pair->index, static_cast<std::uint64_t>(i));
    EXPECT_EQ(pair->capture_time_ns, i * 100 * clock::kNanosPerMilli);  // 10 fps
    const auto n = std::to_string(i + 1);
    EXPECT_TRUE(same_pixels(pair->left,
                            cv::imread((testing::kOpencvData / ("left0" + n + ".jpg")).string())));
    EXPECT_TRUE(same_pixels(pair->right,
                            cv::imread((testing::kOpencvData / ("right0" + n + ".jpg")).string())));
  }
  EXPECT_FALSE(source->read());
}

TEST(SideBySideSource, BadInputsAreClearErrors) {
  TempDir dir;
  clock::ManualClock clock;
  // An odd width cannot be split into two images of one size.
  std::filesystem::create_directory(dir / "odd");
  cv::imwrite((dir / "odd" / "1.png").string(), cv::Mat(4, 7, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_stereo_source(parse_input_uri("sbs:" + (dir / "odd").string()), {}, clock); },
      "frames are 7x4; a side-by-side frame has an even width"));
  // Only camera inputs can be side by side.
  EXPECT_TRUE(throws_with<std::invalid_argument>([&] { parse_input_uri("sbs:alsa:default"); },
                                                 "is not a camera input"));
  EXPECT_TRUE(
      throws_with<std::invalid_argument>([&] { parse_input_uri("sbs:"); }, "needs a camera input"));
  // A side-by-side camera that is not there names its device.
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_stereo_source(parse_input_uri("sbs:camera:95"), {}, clock); },
      "no camera at /dev/video95"));
}

TEST(PairSource, AloeStereoPair) {
  TempDir dir;
  const auto left = copy_side(dir, "L", {"aloeL.jpg"});
  const auto right = copy_side(dir, "R", {"aloeR.jpg"});
  ASSERT_FALSE(::testing::Test::HasFailure());
  clock::ManualClock clock;
  const auto source = open_pair(left, right, clock);
  EXPECT_EQ(source->size(), cv::Size(1282, 1110));
  const auto pair = source->read();
  ASSERT_TRUE(pair);
  EXPECT_TRUE(same_pixels(pair->left, cv::imread((testing::kOpencvData / "aloeL.jpg").string())));
  EXPECT_TRUE(same_pixels(pair->right, cv::imread((testing::kOpencvData / "aloeR.jpg").string())));
  EXPECT_FALSE(source->read());
}

TEST(PairSource, OneSideEndingFirstIsAnError) {
  TempDir dir;
  const auto left = copy_side(dir, "L", numbered("left", 5));
  const auto right = copy_side(dir, "R", numbered("right", 4));
  ASSERT_FALSE(::testing::Test::HasFailure());
  clock::ManualClock clock;
  const auto source = open_pair(left, right, clock);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(source->read());
  EXPECT_TRUE(
      throws_with<SourceError>([&] { source->read(); }, "the right side ended after 4 frames"));
}

TEST(PairSource, SidesOfDifferentSizesAreAnError) {
  TempDir dir;
  const auto left = copy_side(dir, "L", {"aloeL.jpg"});
  const auto right = copy_side(dir, "R", {"right01.jpg"});
  ASSERT_FALSE(::testing::Test::HasFailure());
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>([&] { open_pair(left, right, clock); },
                                       "the left images are 1282x1110 but the right are 640x480"));
}

TEST(PairSource, VideoFilesPairToo) {
  const auto vtest = testing::kOpencvData / "vtest.avi";
  ASSERT_TRUE(have_debian_file(vtest, "opencv-doc"));
  clock::ManualClock clock;
  const auto source = open_pair(vtest, vtest, clock);
  EXPECT_DOUBLE_EQ(source->fps(), 10.0);
  EXPECT_EQ(source->size(), cv::Size(768, 576));
  for (int i = 0; i < 3; ++i) {
    const auto pair = source->read();
    ASSERT_TRUE(pair);
    EXPECT_EQ(pair->index, static_cast<std::uint64_t>(i));
    EXPECT_TRUE(same_pixels(pair->left, pair->right)) << "the same file on both sides";
  }
}

TEST(PairSource, RealtimePaceRunsOnTheInjectedClock) {
  TempDir dir;
  const auto left = copy_side(dir, "L", numbered("left", 3));
  const auto right = copy_side(dir, "R", numbered("right", 3));
  ASSERT_FALSE(::testing::Test::HasFailure());
  clock::ManualClock clock(1000);
  StereoSourceOptions options;
  options.pace = Pace::kRealtime;
  options.fps = 20.0;
  const auto source = open_pair(left, right, clock, options);
  while (source->read()) {
  }
  // Three pairs at 20 fps: the last is due 2 × 50 ms after the first.
  EXPECT_EQ(clock.now_ns(), 1000 + 100 * clock::kNanosPerMilli);
}

TEST(StereoBackends, OnlyPairAndLaterSimAreStereoInputs) {
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_stereo_source(parse_input_uri("sim:scene.yaml"), {}, clock); },
      "sim: input is provided by the scene simulator (sim/) (not built in this build)"));
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_stereo_source(parse_input_uri("camera:0"), {}, clock); },
      "camera:0 is not stereo input; stereo inputs are pair:LEFT,RIGHT, sbs:INPUT, sim:"));
  // A pair of cameras parses and reaches the camera backend, which names the missing device.
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_stereo_source(parse_input_uri("pair:camera:97,camera:96"), {}, clock); },
      "no camera at /dev/video97"));
}

}  // namespace
}  // namespace sigtrack::sources

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/recording_time.hpp"
#include "sigtrack/sources/video_source.hpp"
#include "source_test_support.hpp"

namespace sigtrack::sources {
namespace {

using testing::have_debian_file;
using testing::TempDir;
using testing::throws_with;

const std::filesystem::path kVtest = testing::kOpencvData / "vtest.avi";

// The AVI main header (avih), read without OpenCV, to check what the source reports.
struct AviFacts {
  std::uint32_t micro_sec_per_frame = 0, total_frames = 0, width = 0, height = 0;
};

AviFacts read_avi_facts(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  AviFacts facts;
  const auto at = head.find("avih");
  if (head.compare(0, 4, "RIFF") != 0 || at == std::string::npos) {
    ADD_FAILURE() << path << " has no AVI main header";
    return facts;
  }
  // MainAVIHeader: dwMicroSecPerFrame, dwMaxBytesPerSec, dwPaddingGranularity, dwFlags,
  // dwTotalFrames, dwInitialFrames, dwStreams, dwSuggestedBufferSize, dwWidth, dwHeight.
  std::uint32_t fields[10];
  std::memcpy(fields, head.data() + at + 8, sizeof(fields));  // little-endian, as is x86-64
  facts.micro_sec_per_frame = fields[0];
  facts.total_frames = fields[4];
  facts.width = fields[8];
  facts.height = fields[9];
  return facts;
}

std::unique_ptr<VideoSource> open_text(const std::string& text, clock::Clock& clock,
                                       VideoSourceOptions options = {}) {
  return open_video_source(parse_input_uri(text), options, clock);
}

VideoSourceOptions paced(Pace pace) {
  VideoSourceOptions options;
  options.pace = pace;
  return options;
}

// A grey image whose every pixel is `value`, to recognise a frame after it went through a file.
cv::Mat grey(int value, cv::Size size = {32, 24}) {
  return cv::Mat(size, CV_8UC3, cv::Scalar::all(value));
}

int value_of(const cv::Mat& image) { return static_cast<int>(cv::mean(image)[0] + 0.5); }

TEST(OpencvVideoFileSource, VtestMatchesItsAviHeader) {
  ASSERT_TRUE(have_debian_file(kVtest, "opencv-doc"));
  const auto facts = read_avi_facts(kVtest);
  ASSERT_GT(facts.total_frames, 0u);
  ASSERT_GT(facts.micro_sec_per_frame, 0u);

  clock::ManualClock clock;
  const auto source = open_text(kVtest.string(), clock);  // a bare path: file:
  EXPECT_DOUBLE_EQ(source->fps(), 1e6 / facts.micro_sec_per_frame);
  EXPECT_EQ(source->size(),
            cv::Size(static_cast<int>(facts.width), static_cast<int>(facts.height)));
  EXPECT_EQ(source->size(), cv::Size(768, 576)) << "DATA.md";

  std::uint64_t count = 0;
  clock::Nanos last = -1;
  while (auto frame = source->read()) {
    ASSERT_EQ(frame->index, count);
    ASSERT_EQ(frame->image.size(), cv::Size(768, 576));
    ASSERT_EQ(frame->image.type(), CV_8UC3);
    // index / fps, with the header's frame period.
    ASSERT_EQ(frame->capture_time_ns,
              static_cast<clock::Nanos>(count) * facts.micro_sec_per_frame * 1000);
    ASSERT_GT(frame->capture_time_ns, last);
    last = frame->capture_time_ns;
    ++count;
  }
  EXPECT_EQ(count, facts.total_frames);
  EXPECT_FALSE(source->read());
}

TEST(OpencvVideoFileSource, ContainerTimestampsAreMonotoneAndMatchTheConstantRate) {
  ASSERT_TRUE(have_debian_file(kVtest, "opencv-doc"));
  clock::ManualClock clock;
  const auto source = open_text("file:" + kVtest.string(), clock, [] {
    VideoSourceOptions o;
    o.use_container_timestamps = true;
    return o;
  }());
  clock::Nanos last = -1;
  for (int i = 0; i < 30; ++i) {
    const auto frame = source->read();
    ASSERT_TRUE(frame);
    EXPECT_GE(frame->capture_time_ns, last);
    last = frame->capture_time_ns;
    // vtest.avi is constant-rate at 10 fps; the container's millisecond times, converted from
    // a double, may be off by rounding, hence 1 ms.
    EXPECT_NEAR(static_cast<double>(frame->capture_time_ns), i * 100e6, 1e6) << "frame " << i;
  }
}

TEST(OpencvVideoFileSource, RealtimePaceReleasesFramesAtTheirTimes) {
  ASSERT_TRUE(have_debian_file(kVtest, "opencv-doc"));
  const clock::Nanos t0 = 3 * clock::kNanosPerSecond;
  clock::ManualClock clock(t0);
  const auto source = open_text(kVtest.string(), clock, paced(Pace::kRealtime));
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(source->read());
    // The first frame comes at once, each next one 100 ms (10 fps) later.
    EXPECT_EQ(clock.now_ns() - t0, i * 100 * clock::kNanosPerMilli);
  }

  clock::ManualClock fast_clock(t0);
  const auto fast = open_text(kVtest.string(), fast_clock, paced(Pace::kFast));
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(fast->read());
  EXPECT_EQ(fast_clock.now_ns(), t0);
}

// Writes a small MJPEG AVI with OpenCV's own encoder, frames of grey 0, 80, 160, 240.
void write_grey_avi(const std::filesystem::path& path, int frames, double fps) {
  cv::VideoWriter writer(path.string(), cv::CAP_OPENCV_MJPEG,
                         cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(64, 48));
  ASSERT_TRUE(writer.isOpened()) << "OpenCV cannot write MJPEG AVI to " << path;
  for (int i = 0; i < frames; ++i) writer.write(grey(80 * i, {64, 48}));
}

TEST(OpencvVideoFileSource, SidecarFrameTimesOverrideTheRate) {
  TempDir dir;
  const auto avi = dir / "walk.avi";
  write_grey_avi(avi, 4, 25.0);
  clock::ManualClock clock;

  {
    const auto source = open_text(avi.string(), clock);
    EXPECT_DOUBLE_EQ(source->fps(), 25.0);
    for (int i = 0; i < 4; ++i) {
      const auto frame = source->read();
      ASSERT_TRUE(frame);
      // JPEG of a flat grey is within a level or two of it.
      EXPECT_NEAR(value_of(frame->image), 80 * i, 2);
      EXPECT_EQ(frame->capture_time_ns, i * 40 * clock::kNanosPerMilli);
    }
    EXPECT_FALSE(source->read());
  }

  std::ofstream(dir / "walk.avi.time.yaml")
      << "start_time_ns: 5000\nframe_times_ns: [0, 10, 35, 90]\n";
  {
    const auto source = open_text(avi.string(), clock);
    const clock::Nanos expected[] = {5000, 5010, 5035, 5090};
    for (auto t : expected) EXPECT_EQ(source->read()->capture_time_ns, t);
  }

  std::ofstream(dir / "walk.avi.time.yaml") << "frame_times_ns: [0, 10, 35]\n";
  {
    const auto source = open_text(avi.string(), clock);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(source->read());
    EXPECT_TRUE(throws_with<SourceError>([&] { source->read(); }, "lists 3 frame times"));
  }

  std::ofstream(dir / "walk.avi.time.yaml") << "frame_times_ns: [0, 10, 5, 20]\n";
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text(avi.string(), clock); },
                                       "frame_times_ns decreases at entry 2"));
}

TEST(OpencvVideoFileSource, MissingOrUndecodableFilesAreClearErrors) {
  TempDir dir;
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_text("file:" + (dir / "no.avi").string(), clock); }, "no such video file"));
  std::ofstream(dir / "notes.avi") << "not a video\n";
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_text("file:" + (dir / "notes.avi").string(), clock); }, "notes.avi"));
}

// Image folders -------------------------------------------------------------------------------

TEST(ImageFolderSource, ReadsInNaturalOrderAtTheConfiguredRate) {
  TempDir dir;
  // Written in an order that is neither natural nor lexicographic; the grey level is the number.
  for (int n : {10, 2, 1, 11, 9}) {
    ASSERT_TRUE(cv::imwrite((dir / ("frame" + std::to_string(n) + ".png")).string(), grey(n * 10)));
  }
  std::ofstream(dir / "notes.txt") << "not an image, not a frame\n";
  clock::ManualClock clock;

  const auto source = open_text(dir.path().string(), clock);  // a bare folder: images:
  EXPECT_DOUBLE_EQ(source->fps(), kDefaultImageFolderFps);
  EXPECT_EQ(source->size(), cv::Size(32, 24));
  std::vector<int> order;
  while (auto frame = source->read()) {
    EXPECT_EQ(frame->index, order.size());
    EXPECT_EQ(frame->capture_time_ns,
              static_cast<clock::Nanos>(order.size()) * 100 * clock::kNanosPerMilli);
    order.push_back(value_of(frame->image) / 10);  // PNG is lossless
  }
  EXPECT_EQ(order, (std::vector<int>{1, 2, 9, 10, 11}));

  const auto at25 = open_text("images:" + dir.path().string(), clock, [] {
    VideoSourceOptions o;
    o.fps = 25.0;
    return o;
  }());
  at25->read();
  EXPECT_EQ(at25->read()->capture_time_ns, 40 * clock::kNanosPerMilli);
}

TEST(ImageFolderSource, ZeroPaddedAndPlainNumbersInterleaveByValue) {
  TempDir dir;
  const std::pair<const char*, int> files[] = {
      {"img003.png", 3}, {"img1.png", 1}, {"img02.png", 2}, {"img10.png", 10}};
  for (const auto& [name, n] : files) ASSERT_TRUE(cv::imwrite((dir / name).string(), grey(n * 10)));
  clock::ManualClock clock;
  const auto source = open_text("images:" + dir.path().string(), clock);
  std::vector<int> order;
  while (auto frame = source->read()) order.push_back(value_of(frame->image) / 10);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 10}));
}

TEST(ImageFolderSource, ChessboardImagesAreTheFilesPixels) {
  TempDir dir;
  std::vector<std::filesystem::path> originals;
  for (const char* name : {"left01.jpg", "left02.jpg", "left03.jpg"}) {
    originals.push_back(testing::kOpencvData / name);
    ASSERT_TRUE(have_debian_file(originals.back(), "opencv-doc"));
    std::filesystem::copy_file(originals.back(), dir / name);
  }
  clock::ManualClock clock;
  const auto source = open_text("images:" + dir.path().string(), clock);
  EXPECT_EQ(source->size(), cv::Size(640, 480));  // DATA.md
  for (const auto& original : originals) {
    const auto frame = source->read();
    ASSERT_TRUE(frame);
    const cv::Mat expected = cv::imread(original.string(), cv::IMREAD_COLOR);
    ASSERT_EQ(frame->image.size(), expected.size());
    EXPECT_EQ(cv::norm(frame->image, expected, cv::NORM_INF), 0.0) << original;
  }
  EXPECT_FALSE(source->read());

  const auto grey_source = open_text("images:" + dir.path().string(), clock, [] {
    VideoSourceOptions o;
    o.imread_flags = cv::IMREAD_GRAYSCALE;
    return o;
  }());
  EXPECT_EQ(grey_source->read()->image.type(), CV_8UC1);
}

TEST(ImageFolderSource, AnUnreadableImageIsAnErrorNamingIt) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "1.png").string(), grey(10)));
  std::ofstream(dir / "2.png") << "this is not a PNG";
  ASSERT_TRUE(cv::imwrite((dir / "3.png").string(), grey(30)));
  clock::ManualClock clock;
  const auto source = open_text("images:" + dir.path().string(), clock);
  ASSERT_TRUE(source->read());
  EXPECT_TRUE(throws_with<SourceError>([&] { source->read(); },
                                       "cannot read image '" + (dir / "2.png").string() + "'"));

  std::filesystem::remove(dir / "1.png");  // now the bad one is first: opening fails
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text("images:" + dir.path().string(), clock); },
                                       "2.png"));
}

TEST(ImageFolderSource, AnImageOfAnotherSizeIsAnErrorNamingIt) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "1.png").string(), grey(10)));
  ASSERT_TRUE(cv::imwrite((dir / "2.png").string(), grey(20, {16, 16})));
  clock::ManualClock clock;
  const auto source = open_text("images:" + dir.path().string(), clock);
  ASSERT_TRUE(source->read());
  EXPECT_TRUE(throws_with<SourceError>([&] { source->read(); }, "2.png' is 16x16"));
}

TEST(ImageFolderSource, SidecarTimesApplyAndMustCountTheImages) {
  TempDir dir;
  const auto frames = dir / "frames";
  std::filesystem::create_directory(frames);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(cv::imwrite((frames / (std::to_string(i) + ".png")).string(), grey(i)));
  }
  clock::ManualClock clock;
  // Beside the folder, named after it; the trailing '/' of the URI does not matter.
  std::ofstream(dir / "frames.time.yaml") << "start_time_ns: 1000\nframe_times_ns: [0, 7, 9]\n";
  const auto source = open_text("images:" + frames.string() + "/", clock);
  EXPECT_EQ(source->read()->capture_time_ns, 1000);
  EXPECT_EQ(source->read()->capture_time_ns, 1007);
  EXPECT_EQ(source->read()->capture_time_ns, 1009);

  std::ofstream(dir / "frames.time.yaml") << "frame_times_ns: [0, 7]\n";
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text("images:" + frames.string(), clock); },
                                       "lists 2 frame times but the folder has 3 images"));
}

TEST(SidecarPath, IsBesideTheRecordingNamedAfterIt) {
  const auto cwd = std::filesystem::current_path();
  EXPECT_EQ(sidecar_path("/data/walk.avi"), "/data/walk.avi.time.yaml");
  EXPECT_EQ(sidecar_path("rec/talk.wav"), cwd / "rec/talk.wav.time.yaml");
  EXPECT_EQ(sidecar_path("/data/frames/"), "/data/frames.time.yaml");
  EXPECT_EQ(sidecar_path("/data/frames/."), "/data/frames.time.yaml");
  EXPECT_EQ(sidecar_path("/data/x/../frames"), "/data/frames.time.yaml");
}

TEST(ImageFolderSource, EmptyOrMissingFoldersAreClearErrors) {
  TempDir dir;
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text("images:" + dir.path().string(), clock); },
                                       "no image files"));
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_text("images:" + (dir / "none").string(), clock); }, "no such folder"));
}

TEST(VideoBackends, CameraSchemesNameTheMissingDevice) {
  // The camera backend (OpenCV VideoCapture) is built in; a device that does not exist is a clear
  // error naming the device node, never a hang or a crash.
  clock::ManualClock clock;
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text("camera:97", clock); },
                                       "no camera at /dev/video97"));
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text("v4l2:/dev/video98", clock); },
                                       "no camera at /dev/video98"));
  TempDir dir;
  std::ofstream(dir / "not-a-device") << "x";
  EXPECT_TRUE(throws_with<SourceError>(
      [&] { open_text("v4l2:" + (dir / "not-a-device").string(), clock); },
      "is not a video device"));
  EXPECT_TRUE(throws_with<SourceError>([&] { open_text("alsa:default", clock); },
                                       "alsa:default is not video input"));
  EXPECT_TRUE(has_video_backend(InputUri::Scheme::kFile));
  EXPECT_TRUE(has_video_backend(InputUri::Scheme::kImages));
  EXPECT_TRUE(has_video_backend(InputUri::Scheme::kCamera));
  EXPECT_TRUE(has_video_backend(InputUri::Scheme::kV4l2));
}

}  // namespace
}  // namespace sigtrack::sources

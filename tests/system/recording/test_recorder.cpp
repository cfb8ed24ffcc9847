// The recorder (common sources/recorder.hpp): what it writes is what the node read, and the
// sources read it back with the same samples, frames and capture times.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/recording_time.hpp"
#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/sources/video_recorder.hpp"
#include "sigtrack/sources/video_source.hpp"
#include "temp_dir.hpp"

namespace {

using namespace sigtrack;
using namespace sigtrack::sources;

constexpr int kRate = 48000;
constexpr clock::Nanos kStart = 5'000'000'000;  // an arbitrary capture time of the first sample

// Sample i of channel c: distinct for every frame and channel, exact in float.
float sample(std::uint64_t i, int c) {
  return static_cast<float>((static_cast<double>(i % 1000) - 500.0) / 1024.0 + c / 8.0);
}

// A live-like audio source: `blocks` blocks of `frames` frames; block `gap_after` is followed by
// `gap` frames the device lost (the frame index jumps, as after an ALSA overrun).
class FakeAudio final : public AudioSource {
 public:
  FakeAudio(int channels, int blocks, std::size_t frames, int gap_after, std::uint64_t gap)
      : channels_(channels), blocks_(blocks), frames_(frames), gap_after_(gap_after), gap_(gap) {}
  AudioFormat format() const override { return {kRate, channels_}; }
  std::optional<AudioBlock> read(std::size_t) override {
    if (n_ == blocks_) return std::nullopt;
    AudioBlock b;
    b.format = format();
    b.first_frame_index = index_;
    b.capture_time_ns = kStart + frame_offset_ns(index_, kRate);
    for (std::size_t i = 0; i < frames_; ++i)
      for (int c = 0; c < channels_; ++c) b.samples.push_back(sample(index_ + i, c));
    index_ += frames_;
    if (n_ == gap_after_) index_ += gap_;
    ++n_;
    return b;
  }
  std::string describe() const override { return "fake audio"; }

 private:
  int channels_, blocks_;
  std::size_t frames_;
  int gap_after_;
  std::uint64_t gap_;
  int n_ = 0;
  std::uint64_t index_ = 0;
};

TEST(Recorder, AudioHasEveryChannelSampleAndTheFirstCaptureTime) {
  sigtrack::testing::TempDir dir("recorder");
  constexpr int kChannels = 4, kBlocks = 10, kGapAfter = 3;
  constexpr std::size_t kFrames = 480;
  constexpr std::uint64_t kGap = 96;
  RecorderFiles files;
  {
    auto src = record_audio_source(
        std::make_unique<FakeAudio>(kChannels, kBlocks, kFrames, kGapAfter, kGap),
        {dir.path() / "media", "sound"}, &files);
    while (src->read(kFrames)) {
    }
  }
  EXPECT_EQ(files.media, dir.path() / "media" / "sound.wav");
  SF_INFO info{};
  SNDFILE* f = sf_open(files.media.c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(info.channels, kChannels);
  EXPECT_EQ(info.samplerate, kRate);
  // Every frame read, plus the lost ones as silence.
  const std::uint64_t total = kBlocks * kFrames + kGap;
  EXPECT_EQ(static_cast<std::uint64_t>(info.frames), total);
  EXPECT_EQ(info.format & SF_FORMAT_TYPEMASK, SF_FORMAT_WAV);
  std::vector<float> all(total * kChannels);
  ASSERT_EQ(sf_readf_float(f, all.data(), static_cast<sf_count_t>(total)),
            static_cast<sf_count_t>(total));
  sf_close(f);
  const std::uint64_t gap_at = (kGapAfter + 1) * kFrames;
  for (std::uint64_t i = 0; i < total; ++i) {
    for (int c = 0; c < kChannels; ++c) {
      const float want =
          i >= gap_at && i < gap_at + kGap ? 0.0f : sample(i, c);  // float WAV: bit exact
      ASSERT_EQ(all[i * kChannels + c], want) << "frame " << i << " channel " << c;
    }
  }
  const auto times = read_sidecar(files.media);
  ASSERT_TRUE(times.has_value());
  EXPECT_EQ(times->start_time_ns, kStart);

  // Read back by file:, a block after the gap has the capture time the fake source gave it.
  clock::ManualClock clk;
  auto back = open_audio_source(parse_input_uri("file:" + files.media.string()), {}, clk);
  for (int n = 0; n <= kGapAfter; ++n) ASSERT_TRUE(back->read(kFrames));
  back->read(kGap);  // the silence
  const auto after = back->read(kFrames);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->capture_time_ns, kStart + frame_offset_ns(gap_at + kGap, kRate));
}

// Frames with irregular capture times (a live camera's jitter) and distinct content.
class FakeVideo final : public VideoSource {
 public:
  explicit FakeVideo(int frames) : frames_(frames) {}
  static clock::Nanos time_of(int i) {
    return kStart + i * 33'333'333LL + (i % 3) * 4'000'000LL;  // 0, 4, 8 ms of jitter
  }
  static cv::Mat image_of(int i) {
    cv::Mat m(48, 64, CV_8UC3);
    cv::RNG rng(static_cast<std::uint64_t>(i) + 1);  // noise (nothing hides a loss), the same per i
    rng.fill(m, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
    m.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<std::uint8_t>(i), 1, 2);
    return m;
  }
  std::optional<VideoFrame> read() override {
    if (n_ == frames_) return std::nullopt;
    VideoFrame f;
    f.index = static_cast<std::uint64_t>(n_);
    f.capture_time_ns = time_of(n_);
    f.image = image_of(n_);
    ++n_;
    return f;
  }
  double fps() const override { return 30.0; }
  cv::Size size() const override { return {64, 48}; }
  std::string describe() const override { return "fake video"; }

 private:
  int frames_;
  int n_ = 0;
};

bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(Recorder, VideoIsLosslessWithEachFramesCaptureTime) {
  sigtrack::testing::TempDir dir("recorder");
  constexpr int kFrames = 12;
  auto fake = std::make_unique<FakeVideo>(kFrames);
  RecorderFiles files;
  std::vector<cv::Mat> written;
  {
    auto src = record_video_source(std::move(fake), {dir.path(), "face"}, &files);
    while (auto f = src->read()) written.push_back(f->image);
  }
  ASSERT_EQ(written.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(files.media.filename(), "face.mkv");
  const auto times = read_sidecar(files.media);
  ASSERT_TRUE(times.has_value());
  EXPECT_EQ(times->start_time_ns, FakeVideo::time_of(0));
  ASSERT_EQ(times->frame_times_ns.size(), static_cast<std::size_t>(kFrames));
  for (int i = 1; i < kFrames; ++i)
    EXPECT_LT(times->frame_times_ns[i - 1], times->frame_times_ns[i]);

  clock::ManualClock clk;
  auto back = open_video_source(parse_input_uri("file:" + files.media.string()), {}, clk);
  for (int i = 0; i < kFrames; ++i) {
    const auto f = back->read();
    ASSERT_TRUE(f) << "frame " << i;
    EXPECT_EQ(f->capture_time_ns, FakeVideo::time_of(i)) << "frame " << i;
    EXPECT_TRUE(same_image(f->image, FakeVideo::image_of(i)))
        << "frame " << i << " differs (FFV1 is lossless)";
  }
  EXPECT_FALSE(back->read());
}

TEST(Recorder, AReopenedSourceGetsANewFileNotAnOverwrite) {
  sigtrack::testing::TempDir dir("recorder");
  RecorderFiles first, second;
  for (auto* files : {&first, &second}) {
    auto src = record_video_source(std::make_unique<FakeVideo>(2), {dir.path(), "face"}, files);
    while (src->read()) {
    }
  }
  EXPECT_EQ(first.media.filename(), "face.mkv");
  EXPECT_EQ(second.media.filename(), "face-1.mkv");
  EXPECT_TRUE(std::filesystem::exists(first.media));
}

class FakeStereo final : public StereoSource {
 public:
  std::optional<StereoFramePair> read() override {
    if (n_ == 4) return std::nullopt;
    StereoFramePair p;
    p.index = static_cast<std::uint64_t>(n_);
    p.capture_time_ns = FakeVideo::time_of(n_ * 6);  // 5 pairs/s
    p.left = FakeVideo::image_of(n_);
    p.right = FakeVideo::image_of(n_ + 100);
    ++n_;
    return p;
  }
  double fps() const override { return 5.0; }
  cv::Size size() const override { return {64, 48}; }
  std::string describe() const override { return "fake stereo"; }

 private:
  int n_ = 0;
};

TEST(Recorder, StereoPairsReadBackByPair) {
  sigtrack::testing::TempDir dir("recorder");
  auto fake = std::make_unique<FakeStereo>();
  RecorderFiles files;
  {
    auto src = record_stereo_source(std::move(fake), {dir.path(), "stereo"}, &files);
    while (src->read()) {
    }
  }
  EXPECT_EQ(files.media.filename(), "stereo-left.mkv");
  EXPECT_EQ(files.right.filename(), "stereo-right.mkv");
  clock::ManualClock clk;
  auto back = open_stereo_source(
      parse_input_uri("pair:" + files.media.string() + "," + files.right.string()), {}, clk);
  for (int i = 0; i < 4; ++i) {
    const auto p = back->read();
    ASSERT_TRUE(p);
    EXPECT_EQ(p->capture_time_ns, FakeVideo::time_of(i * 6));
    EXPECT_TRUE(same_image(p->left, FakeVideo::image_of(i)));
    EXPECT_TRUE(same_image(p->right, FakeVideo::image_of(i + 100)));
  }
  EXPECT_FALSE(back->read());
}

// Replay: a paced recording with a start time waits for it before its first sample.
TEST(Recorder, APacedRecordingIsHeldUntilItsStartTime) {
  sigtrack::testing::TempDir dir("recorder");
  RecorderFiles files;
  {
    auto src = record_audio_source(std::make_unique<FakeAudio>(2, 3, 480, -1, 0),
                                   {dir.path(), "sound"}, &files);
    while (src->read(480)) {
    }
  }
  const auto uri = parse_input_uri("file:" + files.media.string());
  constexpr clock::Nanos kNow = 1'000'000'000, kReplayStart = 3'000'000'000;
  clock::ManualClock clk(kNow);
  AudioSourceOptions o;
  o.pace = Pace::kRealtime;
  o.start_time_ns = kReplayStart;
  auto held = wrap_node_source(open_audio_source(uri, o, clk), uri, o, clk, {}, "sound");
  EXPECT_EQ(clk.now_ns(), kNow);  // opening does not wait
  const auto first = held->read(480);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->capture_time_ns, kReplayStart);
  EXPECT_GE(clk.now_ns(), kReplayStart);  // the first sample was released at its time

  // Fast pace (batch) never waits.
  clock::ManualClock fast_clk(kNow);
  o.pace = Pace::kFast;
  auto fast = wrap_node_source(open_audio_source(uri, o, fast_clk), uri, o, fast_clk, {}, "sound");
  ASSERT_TRUE(fast->read(480));
  EXPECT_EQ(fast_clk.now_ns(), kNow);

  // A start an hour and more ahead (a wall-clock time by mistake) is refused, not waited for.
  o.pace = Pace::kRealtime;
  o.start_time_ns = clk.now_ns() + kMaxStartHoldNs + 1;
  EXPECT_THROW(wrap_node_source(open_audio_source(uri, o, clk), uri, o, clk, {}, "sound"),
               SourceError);
}

// A node told to stop while its source waits for --start-time-ns stops then, not at the start:
// the held read polls the node's stop flag and ends the stream (audio and video alike).
TEST(Recorder, AHeldReadEndsTheStreamWhenTheNodeIsToldToStop) {
  sigtrack::testing::TempDir dir("recorder");
  RecorderFiles audio_files, video_files;
  {
    auto a = record_audio_source(std::make_unique<FakeAudio>(2, 3, 480, -1, 0),
                                 {dir.path(), "sound"}, &audio_files);
    while (a->read(480)) {
    }
    auto v =
        record_video_source(std::make_unique<FakeVideo>(4), {dir.path(), "face"}, &video_files);
    while (v->read()) {
    }
  }
  constexpr clock::Nanos kNow = 1'000'000'000, kReplayStart = kNow + 600 * clock::kNanosPerSecond;
  constexpr int kPollsBeforeStop = 3;
  {
    clock::ManualClock clk(kNow);
    int polls = 0;
    AudioSourceOptions o;
    o.pace = Pace::kRealtime;
    o.start_time_ns = kReplayStart;
    o.stop_requested = [&polls] { return ++polls > kPollsBeforeStop; };
    const auto uri = parse_input_uri("file:" + audio_files.media.string());
    auto held = wrap_node_source(open_audio_source(uri, o, clk), uri, o, clk, {}, "sound");
    EXPECT_FALSE(held->read(480));  // end of stream, not the first block
    EXPECT_EQ(polls, kPollsBeforeStop + 1);
    EXPECT_LT(clk.now_ns(), kReplayStart);  // it slept a few polls, not until the start
  }
  {
    clock::ManualClock clk(kNow);
    int polls = 0;
    VideoSourceOptions o;
    o.pace = Pace::kRealtime;
    o.start_time_ns = kReplayStart;
    o.stop_requested = [&polls] { return ++polls > kPollsBeforeStop; };
    const auto uri = parse_input_uri("file:" + video_files.media.string());
    auto held = wrap_node_source(open_video_source(uri, o, clk), uri, o, clk, {}, "face");
    EXPECT_FALSE(held->read());
    EXPECT_LT(clk.now_ns(), kReplayStart);
  }
  {
    // Not told to stop: it waits for the start and gives the first block then.
    clock::ManualClock clk(kNow);
    AudioSourceOptions o;
    o.pace = Pace::kRealtime;
    o.start_time_ns = kReplayStart;
    o.stop_requested = [] { return false; };
    const auto uri = parse_input_uri("file:" + audio_files.media.string());
    auto held = wrap_node_source(open_audio_source(uri, o, clk), uri, o, clk, {}, "sound");
    const auto first = held->read(480);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->capture_time_ns, kReplayStart);
    EXPECT_GE(clk.now_ns(), kReplayStart);
  }
}

}  // namespace

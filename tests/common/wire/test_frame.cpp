#include <gtest/gtest.h>

#include <random>

#include "sigtrack/wire/frame.hpp"

namespace sigtrack::wire {
namespace {

TEST(FrameHeader, GoldenBytes) {
  // Written out by hand from the layout in frame.hpp: "SIGT", version 1, flags 0,
  // type 16 (SOUND_EVENT) big-endian, length 0x00012345 big-endian.
  FrameHeader header;
  header.type = 16;
  header.payload_bytes = 0x12345;
  const auto bytes = encode_frame_header(header);
  const std::array<std::uint8_t, 12> golden{0x53, 0x49, 0x47, 0x54, 0x01, 0x00,
                                            0x00, 0x10, 0x00, 0x01, 0x23, 0x45};
  EXPECT_EQ(bytes, golden);
}

TEST(FrameDecoder, DecodesFramesSplitAtEveryByte) {
  v1::Heartbeat hb;
  hb.set_local_time_ns(123456789);
  const std::string a = encode_frame(v1::HEARTBEAT, hb);
  const std::string b = encode_frame(v1::SOUND_EVENT, std::string_view("xyz"));
  const std::string stream = a + b;
  for (std::size_t split = 0; split <= stream.size(); ++split) {
    FrameDecoder decoder;
    ASSERT_TRUE(decoder.feed(std::string_view(stream).substr(0, split)));
    std::vector<Frame> frames;
    while (auto f = decoder.next()) frames.push_back(*f);
    ASSERT_TRUE(decoder.feed(std::string_view(stream).substr(split)));
    while (auto f = decoder.next()) frames.push_back(*f);
    ASSERT_EQ(frames.size(), 2u) << "split at " << split;
    EXPECT_EQ(frames[0].type, v1::HEARTBEAT);
    v1::Heartbeat back;
    ASSERT_TRUE(back.ParseFromString(frames[0].payload));
    EXPECT_EQ(back.local_time_ns(), 123456789);
    EXPECT_EQ(frames[1].type, v1::SOUND_EVENT);
    EXPECT_EQ(frames[1].payload, "xyz");
    EXPECT_EQ(decoder.buffered_bytes(), 0u);
  }
}

TEST(FrameDecoder, EmptyPayloadIsAFrame) {
  FrameDecoder decoder;
  ASSERT_TRUE(decoder.feed(encode_frame(v1::HEARTBEAT, std::string_view{})));
  auto f = decoder.next();
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(f->payload.empty());
}

TEST(FrameDecoder, PartialFrameWaits) {
  const std::string frame = encode_frame(v1::SOUND_EVENT, std::string(100, 'a'));
  FrameDecoder decoder;
  ASSERT_TRUE(decoder.feed(std::string_view(frame).substr(0, 60)));
  EXPECT_FALSE(decoder.next().has_value());
  EXPECT_EQ(decoder.error(), FrameError::kNone);
  EXPECT_EQ(decoder.buffered_bytes(), 60u);
}

TEST(FrameDecoder, RejectsBadMagic) {
  std::string frame = encode_frame(v1::HEARTBEAT, std::string_view("a"));
  frame[0] = 'X';
  FrameDecoder decoder;
  EXPECT_FALSE(decoder.feed(frame));
  EXPECT_EQ(decoder.error(), FrameError::kBadMagic);
  EXPECT_FALSE(decoder.next().has_value());
}

TEST(FrameDecoder, RejectsOtherVersion) {
  std::string frame = encode_frame(v1::HEARTBEAT, std::string_view("a"));
  frame[4] = 2;
  FrameDecoder decoder;
  EXPECT_FALSE(decoder.feed(frame));
  EXPECT_EQ(decoder.error(), FrameError::kBadVersion);
}

TEST(FrameDecoder, RejectsReservedFlags) {
  std::string frame = encode_frame(v1::HEARTBEAT, std::string_view("a"));
  frame[5] = 0x01;
  FrameDecoder decoder;
  EXPECT_FALSE(decoder.feed(frame));
  EXPECT_EQ(decoder.error(), FrameError::kBadFlags);
}

TEST(FrameDecoder, RejectsUnknownType) {
  std::string frame = encode_frame(v1::HEARTBEAT, std::string_view("a"));
  frame[6] = 0x7f;
  FrameDecoder decoder;
  EXPECT_FALSE(decoder.feed(frame));
  EXPECT_EQ(decoder.error(), FrameError::kUnknownType);
}

TEST(FrameDecoder, RejectsLengthOverMaximumFromTheHeaderAlone) {
  FrameHeader header;
  header.type = v1::SOUND_EVENT;
  header.payload_bytes = 1025;
  const auto head = encode_frame_header(header);
  FrameDecoder decoder(1024);
  // Only the header arrives: the decoder must refuse without waiting for 1025 bytes.
  EXPECT_FALSE(decoder.feed(std::span<const std::uint8_t>(head)));
  EXPECT_EQ(decoder.error(), FrameError::kTooLarge);
}

TEST(FrameDecoder, AcceptsLengthAtMaximum) {
  FrameDecoder decoder(1024);
  ASSERT_TRUE(decoder.feed(encode_frame(v1::SOUND_EVENT, std::string(1024, 'z'))));
  EXPECT_TRUE(decoder.next().has_value());
}

TEST(FrameDecoder, RandomBytesNeverCrashAndUsuallyFail) {
  std::mt19937 rng(7);
  int failed = 0;
  for (int i = 0; i < 1000; ++i) {
    std::string junk(1 + rng() % 64, '\0');
    for (auto& c : junk) c = static_cast<char>(rng());
    FrameDecoder decoder(4096);
    decoder.feed(junk);
    while (decoder.next()) {
    }
    if (decoder.error() != FrameError::kNone) ++failed;
  }
  // A random first byte is 'S' only 1/256 of the time: almost every stream must be refused.
  EXPECT_GT(failed, 980);
}

TEST(FrameDecoder, StaysFailedAfterAnError) {
  FrameDecoder decoder;
  EXPECT_FALSE(decoder.feed(std::string_view("garbage-bytes")));
  EXPECT_FALSE(decoder.feed(encode_frame(v1::HEARTBEAT, std::string_view{})));
  EXPECT_FALSE(decoder.next().has_value());
}

}  // namespace
}  // namespace sigtrack::wire

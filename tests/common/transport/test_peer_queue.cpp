#include <gtest/gtest.h>

#include "details/peer_queue.hpp"

namespace sigtrack::transport::details {
namespace {

std::shared_ptr<const std::string> frame(const std::string& s) {
  return std::make_shared<const std::string>(s);
}

std::vector<std::string> drain(PeerQueue& q) {
  std::vector<std::shared_ptr<const std::string>> out;
  q.take(out, 1000, 1u << 30);
  std::vector<std::string> s;
  for (auto& f : out) s.push_back(*f);
  return s;
}

TEST(PeerQueue, DropsOldestBeyondTheFrameBound) {
  PeerQueue q(3, 1 << 20);
  std::size_t dropped = 0;
  for (const char* s : {"a", "b", "c", "d", "e"}) dropped += q.push(v1::SOUND_EVENT, frame(s));
  EXPECT_EQ(dropped, 2u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(drain(q), (std::vector<std::string>{"c", "d", "e"}));
}

TEST(PeerQueue, DropsOldestBeyondTheByteBound) {
  PeerQueue q(100, 10);
  q.push(v1::SOUND_EVENT, frame("aaaa"));
  q.push(v1::SOUND_EVENT, frame("bbbb"));
  EXPECT_EQ(q.bytes(), 8u);
  q.push(v1::SOUND_EVENT, frame("cccc"));  // 12 bytes > 10: "aaaa" goes
  EXPECT_EQ(q.bytes(), 8u);
  EXPECT_EQ(drain(q), (std::vector<std::string>{"bbbb", "cccc"}));
  EXPECT_EQ(q.bytes(), 0u);
}

TEST(PeerQueue, KeepsANewestFrameLargerThanTheByteBound) {
  PeerQueue q(100, 10);
  q.push(v1::SOUND_EVENT, frame("small"));
  q.push(v1::SOUND_EVENT, frame(std::string(50, 'x')));
  EXPECT_EQ(q.frames(), 1u);
  EXPECT_EQ(drain(q)[0].size(), 50u);
}

TEST(PeerQueue, MotorCommandsAreLatestWins) {
  PeerQueue q(100, 1 << 20);
  q.push(v1::MOTOR_COMMAND, frame("cmd1"));
  q.push(v1::SOUND_EVENT, frame("s1"));
  q.push(v1::MOTOR_COMMAND, frame("cmd2"));
  q.push(v1::MOTOR_COMMAND, frame("cmd3"));
  EXPECT_EQ(q.superseded(), 2u);
  EXPECT_EQ(q.dropped(), 0u);  // superseded commands are not losses
  EXPECT_EQ(drain(q), (std::vector<std::string>{"s1", "cmd3"}));
}

TEST(PeerQueue, TakeRespectsItsLimits) {
  PeerQueue q(100, 1 << 20);
  for (int i = 0; i < 10; ++i) q.push(v1::SOUND_EVENT, frame("12345"));
  std::vector<std::shared_ptr<const std::string>> out;
  q.take(out, 4, 1 << 20);
  EXPECT_EQ(out.size(), 4u);
  out.clear();
  q.take(out, 100, 12);  // stops once 12 bytes are reached: 3 frames of 5
  EXPECT_EQ(out.size(), 3u);
  EXPECT_EQ(q.frames(), 3u);
}

}  // namespace
}  // namespace sigtrack::transport::details

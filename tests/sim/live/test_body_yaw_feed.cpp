// The body-yaw feed: motor states in, the yaw at any capture time out (interpolated between
// states, extrapolated within a bound past the newest), and the MotorState message it reads.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sim/body_yaw_feed.hpp"

namespace sigtrack::sim {
namespace {

constexpr clock::Nanos kMs = clock::kNanosPerMilli;

TEST(BodyYawFeed, NothingBeforeAnyMotorState) {
  const BodyYawFeed feed;
  EXPECT_FALSE(feed.has_motor_state());
  EXPECT_FALSE(feed.motion_at(0).has_value());
  EXPECT_FALSE(feed.yaw_at(123 * kMs).has_value());
}

TEST(BodyYawFeed, InterpolatesBetweenStates) {
  BodyYawFeed feed;
  feed.update({1000 * kMs, 10.0, 20.0});
  feed.update({1100 * kMs, 12.0, 40.0});
  // A quarter of the way: yaw 10 + 0.25 * 2, velocity 20 + 0.25 * 20.
  const auto m = feed.motion_at(1025 * kMs);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->yaw_deg, 10.5, 1e-12);
  EXPECT_NEAR(m->yaw_rate_deg_s, 25.0, 1e-12);
  EXPECT_NEAR(*feed.yaw_at(1100 * kMs), 12.0, 1e-12);
}

TEST(BodyYawFeed, InterpolatesTheShorterWayRound) {
  BodyYawFeed feed;
  feed.update({0, 170.0, 0.0});
  feed.update({100 * kMs, -170.0, 0.0});
  // 170 -> -170 is 20 deg counter-clockwise through 180, not 340 clockwise: halfway is 180.
  EXPECT_NEAR(*feed.yaw_at(50 * kMs), 180.0, 1e-9);
}

TEST(BodyYawFeed, ExtrapolatesWithinTheBoundThenHolds) {
  BodyYawFeedOptions options;
  options.max_extrapolation_s = 0.2;
  BodyYawFeed feed(options);
  feed.update({1000 * kMs, 5.0, 30.0});
  // 100 ms on at 30 deg/s: 8 deg, still turning.
  auto m = feed.motion_at(1100 * kMs);
  EXPECT_NEAR(m->yaw_deg, 8.0, 1e-12);
  EXPECT_NEAR(m->yaw_rate_deg_s, 30.0, 1e-12);
  // 500 ms on: only the first 200 ms count (5 + 6), and the body is taken as stopped.
  m = feed.motion_at(1500 * kMs);
  EXPECT_NEAR(m->yaw_deg, 11.0, 1e-12);
  EXPECT_EQ(m->yaw_rate_deg_s, 0.0);
  // Before the oldest state: held.
  m = feed.motion_at(900 * kMs);
  EXPECT_NEAR(m->yaw_deg, 5.0, 1e-12);
  EXPECT_EQ(m->yaw_rate_deg_s, 0.0);
}

TEST(BodyYawFeed, OutOfOrderStatesAreSortedAndSameTimeReplaces) {
  BodyYawFeed feed;
  feed.update({200 * kMs, 20.0, 0.0});
  feed.update({0, 0.0, 0.0});
  feed.update({100 * kMs, 99.0, 0.0});
  feed.update({100 * kMs, 10.0, 0.0});  // replaces the 99
  EXPECT_EQ(feed.size(), 3u);
  EXPECT_NEAR(*feed.yaw_at(50 * kMs), 5.0, 1e-12);
  EXPECT_NEAR(*feed.yaw_at(150 * kMs), 15.0, 1e-12);
}

TEST(BodyYawFeed, KeepsAtMostMaxSamples) {
  BodyYawFeedOptions options;
  options.max_samples = 5;
  BodyYawFeed feed(options);
  for (int i = 0; i < 20; ++i) feed.update({i * 100 * kMs, static_cast<double>(i), 0.0});
  EXPECT_EQ(feed.size(), 5u);
  // The oldest kept is state 15: earlier times hold its yaw.
  EXPECT_NEAR(*feed.yaw_at(0), 15.0, 1e-12);
}

TEST(BodyYawFeed, MotorStateMessageBecomesAnUpdate) {
  v1::MotorState state;
  state.mutable_header()->set_capture_time_ns(5 * clock::kNanosPerSecond);
  state.set_body_yaw_deg(-12.5);
  state.set_velocity_deg_s(7.0);
  state.set_mode(v1::MOTOR_TRACKING);
  const auto sample = motor_sample(state);
  ASSERT_TRUE(sample.has_value());
  EXPECT_EQ(sample->capture_time_ns, 5 * clock::kNanosPerSecond);
  EXPECT_EQ(sample->yaw_deg, -12.5);
  EXPECT_EQ(sample->velocity_deg_s, 7.0);

  BodyYawFeed feed;
  EXPECT_TRUE(update_from_motor_state(feed, state));
  EXPECT_NEAR(*feed.yaw_at(5 * clock::kNanosPerSecond), -12.5, 1e-12);
  // A motor whose yaw sensor is lost says nothing about where the body is.
  state.set_mode(v1::MOTOR_ERROR);
  state.set_body_yaw_deg(0.0);
  state.mutable_header()->set_capture_time_ns(6 * clock::kNanosPerSecond);
  EXPECT_FALSE(update_from_motor_state(feed, state));
  EXPECT_EQ(feed.size(), 1u);
}

// Updates from one thread while another reads: a time between two states already written is
// always interpolated between them (all states lie on yaw = t in ms), never seen half-inserted.
TEST(BodyYawFeed, ConcurrentUpdatesAndReads) {
  BodyYawFeedOptions options;
  options.max_samples = 10000;
  BodyYawFeed feed(options);
  feed.update({0, 0.0, 1000.0});  // 1 deg per ms
  std::atomic<int> written{0};
  std::thread writer([&] {
    for (int i = 1; i <= 5000; ++i) {
      feed.update({i * kMs, static_cast<double>(i), 1000.0});
      written = i;
    }
  });
  int reads = 0;
  while (written < 5000 || reads < 100) {
    const int upto = written;
    if (upto == 0) continue;
    const clock::Nanos t = static_cast<clock::Nanos>(reads % upto) * kMs + kMs / 2;
    const auto m = feed.motion_at(t);
    ASSERT_TRUE(m.has_value());
    ASSERT_NEAR(m->yaw_deg, static_cast<double>(t) / kMs, 1e-9) << t;
    ++reads;
  }
  writer.join();
  EXPECT_EQ(feed.size(), 5001u);
}

}  // namespace
}  // namespace sigtrack::sim

// Two (or three) real processes on loopback, talking through the real transport.
#include <gtest/gtest.h>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"

namespace sigtrack {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::field;

std::uint64_t u64(const std::string& text, const std::string& key) {
  const auto v = field(text, key);
  if (!v) ADD_FAILURE() << "no '" << key << "=' in: " << text;
  return v ? std::stoull(*v) : 0;
}

class TwoProcess : public ::testing::Test {
 protected:
  testing::TempDir tmp{"twoproc"};
  const std::filesystem::path& dir = tmp.path();
  std::uint16_t port = testing::free_port();
  std::string endpoint() const { return "127.0.0.1:" + std::to_string(port); }
};

TEST_F(TwoProcess, AMillionSmallEventsArriveInOrderWithoutLoss) {
  // The queue bound is raised so that a scheduling hiccup of the subscriber (2 cores, other
  // tests running) is absorbed rather than dropped: the claim is "no loss when it keeps up".
  // The publisher lingers until its queue is drained: a subscriber slower than 250 kHz (sanitizer
  // builds reach about 90 kHz) would otherwise lose the tail when the publisher exits.
  ChildProcess pub(
      "sig-probe",
      {"publish", "--count", "1000000", "--rate", "250000", "--payload-bytes", "100", "--listen",
       endpoint(), "--name", "sound", "--deployment.transport.max_queue_frames", "1000000",
       "--deployment.transport.max_queue_bytes", "536870912", "--wait-timeout", "20", "--linger",
       "30"},
      dir, "pub");
  ChildProcess sub("sig-probe",
                   {"subscribe", "--from", endpoint(), "--expect-node", "sound", "--count",
                    "1000000", "--check-order", "--name", "association", "--timeout", "60"},
                   dir, "sub");
  const auto sub_status = sub.wait(90s);
  const auto pub_status = pub.wait(30s);
  ASSERT_EQ(sub_status, 0) << sub.out() << sub.err();
  ASSERT_EQ(pub_status, 0) << pub.out() << pub.err();
  EXPECT_EQ(u64(sub.out(), "received"), 1'000'000u);
  EXPECT_EQ(u64(sub.out(), "gaps"), 0u);
  EXPECT_EQ(u64(pub.out(), "published"), 1'000'000u);
  EXPECT_EQ(u64(pub.out(), "dropped"), 0u);
}

TEST_F(TwoProcess, ASubscriberThatStopsReadingDoesNotSlowThePublisher) {
  // 200 000 events of 1 kB at 100 kHz: 200 MB for the stalled peer, far beyond its socket
  // buffers and its 100 000-frame queue, so it must lose frames while the other peer receives
  // every one. A publisher that blocked on the stalled peer would never finish.
  ChildProcess pub("sig-probe",
                   {"publish", "--count", "200000", "--rate", "100000", "--payload-bytes", "1000",
                    "--listen", endpoint(), "--name", "sound", "--wait-subscribers", "2",
                    "--wait-timeout", "20", "--deployment.transport.max_queue_frames", "100000",
                    "--deployment.transport.max_queue_bytes", "268435456"},
                   dir, "pub");
  ChildProcess good("sig-probe",
                    {"subscribe", "--from", endpoint(), "--count", "200000", "--check-order",
                     "--name", "association", "--timeout", "60"},
                    dir, "good");
  ChildProcess stalled("sig-probe",
                       {"subscribe", "--from", endpoint(), "--stall-after", "1000",
                        "--stall-seconds", "120", "--name", "viewer", "--timeout", "150"},
                       dir, "stalled");
  ASSERT_EQ(good.wait(90s), 0) << good.out() << good.err();
  ASSERT_EQ(pub.wait(30s), 0) << pub.out() << pub.err();
  EXPECT_EQ(u64(good.out(), "received"), 200'000u);
  EXPECT_EQ(u64(good.out(), "gaps"), 0u);
  // Every drop was the stalled peer's (the good one may have left before the summary).
  EXPECT_GT(u64(pub.out(), "peer.viewer.dropped"), 0u) << pub.out();
  EXPECT_EQ(u64(pub.out(), "dropped"), u64(pub.out(), "peer.viewer.dropped")) << pub.out();
  EXPECT_NE(pub.err().find("subscriber 'viewer'"), std::string::npos) << pub.err();
  EXPECT_NE(pub.err().find("is not keeping up"), std::string::npos) << pub.err();
  EXPECT_FALSE(stalled.wait(0ms).has_value()) << "the stalled subscriber should still be connected";
  stalled.signal(SIGTERM);
  EXPECT_EQ(stalled.wait(10s), 0) << stalled.err();
}

TEST_F(TwoProcess, KilledPublisherIsReconnectedAfterRestart) {
  auto first = std::make_unique<ChildProcess>(
      "sig-probe",
      std::vector<std::string>{"publish", "--count", "0", "--rate", "2000", "--listen", endpoint(),
                               "--name", "sound"},
      dir, "pub1");
  ChildProcess sub("sig-probe",
                   {"subscribe", "--from", endpoint(), "--expect-node", "sound", "--count", "3000",
                    "--min-connects", "2", "--name", "association", "--timeout", "60",
                    "--deployment.transport.reconnect_max_ms", "500"},
                   dir, "sub");
  // The subscriber's own word that the session is up (authenticated): the publisher logs the
  // subscriber at its hello, and a kill right then left the first session unfinished, so the
  // subscriber counted one connection only (CI, 2026-12-14).
  ASSERT_TRUE(first->wait_for_log("subscriber 'association'", 20s)) << first->err();
  ASSERT_TRUE(sub.wait_for_log("subscribed to", 20s)) << sub.err();
  first->signal(SIGKILL);
  ASSERT_EQ(first->wait(10s), 128 + SIGKILL);
  ASSERT_TRUE(sub.wait_for_log("publisher closed the connection", 10s) ||
              sub.err().find("read failed") != std::string::npos)
      << sub.err();
  ChildProcess second(
      "sig-probe",
      {"publish", "--count", "0", "--rate", "2000", "--listen", endpoint(), "--name", "sound"}, dir,
      "pub2");
  ASSERT_EQ(sub.wait(60s), 0) << sub.out() << sub.err();
  EXPECT_EQ(u64(sub.out(), "connects"), 2u);
  EXPECT_GE(u64(sub.out(), "received"), 3000u);
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait(10s), 0) << second.err();
}

TEST_F(TwoProcess, CleanStopOnSigterm) {
  ChildProcess pub("sig-probe",
                   {"publish", "--count", "0", "--rate", "100", "--listen", endpoint(), "--name",
                    "sound", "--wait-subscribers", "0"},
                   dir, "pub");
  ASSERT_TRUE(pub.wait_for_log("publishing on", 20s)) << pub.err();
  pub.signal(SIGTERM);
  EXPECT_EQ(pub.wait(10s), 0) << pub.err();
  EXPECT_NE(pub.err().find("stopping"), std::string::npos) << pub.err();
}

}  // namespace
}  // namespace sigtrack

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

#include "sigtrack/transport/executor.hpp"
#include "sigtrack/transport/publisher.hpp"
#include "sigtrack/transport/subscriber.hpp"
#include "transport_test_util.hpp"

namespace sigtrack::transport {
namespace {

using namespace testing;
using std::chrono::milliseconds;

// Collects sequence numbers of received sound events.
struct Inbox {
  std::mutex mu;
  std::vector<std::uint64_t> seqs;
  std::vector<v1::MessageType> types;
  void attach(Subscriber& sub) {
    sub.on_event(
        [this](v1::MessageType type, const std::string&, const google::protobuf::Message& m) {
          std::lock_guard lock(mu);
          types.push_back(type);
          const auto* h = wire::header_of(m);
          seqs.push_back(h ? h->sequence() : 0);
        });
  }
  std::size_t size() {
    std::lock_guard lock(mu);
    return seqs.size();
  }
};

class PubSub : public ::testing::Test {
 protected:
  void SetUp() override { executor.start(); }
  void TearDown() override { executor.stop(); }

  std::unique_ptr<Publisher> make_publisher(TransportOptions o = options_for("sound")) {
    auto p = std::make_unique<Publisher>(executor.context(), std::move(o), "127.0.0.1", 0,
                                         clock::SteadyClock::instance(), pub_log.logger);
    p->start();
    return p;
  }
  std::unique_ptr<Subscriber> make_subscriber(std::uint16_t port, TransportOptions o,
                                              std::vector<v1::MessageType> topics,
                                              std::string expected = "sound") {
    return std::make_unique<Subscriber>(
        executor.context(), std::move(o), Endpoint{std::move(expected), "127.0.0.1", port},
        std::move(topics), clock::SteadyClock::instance(), sub_log.logger);
  }
  void publish_until_received(Publisher& pub, Inbox& inbox, std::size_t n) {
    for (std::uint64_t i = 1; i <= n; ++i) pub.publish(sound_event(i));
    ASSERT_TRUE(wait_for([&] { return inbox.size() >= n; })) << "received " << inbox.size();
  }

  Executor executor{2};
  CapturedLog pub_log{"pub"};
  CapturedLog sub_log{"sub"};
};

TEST_F(PubSub, DeliversInOrderOnlyTheSubscribedTopics) {
  auto pub = make_publisher();
  auto sub = make_subscriber(pub->port(), options_for("association"), {v1::SOUND_EVENT});
  Inbox inbox;
  inbox.attach(*sub);
  sub->start();
  ASSERT_TRUE(wait_for([&] { return pub->subscriber_count(v1::SOUND_EVENT) == 1; }));
  EXPECT_EQ(pub->subscriber_count(v1::FACE_FRAME), 0u);
  for (std::uint64_t i = 1; i <= 1000; ++i) {
    pub->publish(sound_event(i));
    v1::FaceFrame face;  // not subscribed: must not arrive
    face.mutable_header()->set_sequence(i);
    pub->publish(face);
  }
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 1000; }));
  std::lock_guard lock(inbox.mu);
  ASSERT_EQ(inbox.seqs.size(), 1000u);
  for (std::size_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(inbox.seqs[i], i + 1);
    EXPECT_EQ(inbox.types[i], v1::SOUND_EVENT);
  }
  EXPECT_TRUE(pub_log.contains("subscriber 'association'"));
}

TEST_F(PubSub, WrongKeyIsRefusedAndLoggedOnBothSides) {
  auto pub = make_publisher();
  auto sub = make_subscriber(pub->port(), options_for("association", "another-key-000000000"),
                             {v1::SOUND_EVENT});
  Inbox inbox;
  inbox.attach(*sub);
  sub->start();
  // The subscriber checks the publisher's MAC first and refuses it: both keys differ.
  ASSERT_TRUE(sub_log.eventually_contains("wrong key"));
  ASSERT_TRUE(wait_for([&] { return sub->stats().auth_failures >= 1; }));
  EXPECT_EQ(pub->subscriber_count(), 0u);
  pub->publish(sound_event(1));
  EXPECT_EQ(inbox.size(), 0u);
  EXPECT_EQ(sub->stats().connects, 0u);
}

TEST_F(PubSub, ClientWithWrongKeyIsRefusedByThePublisher) {
  auto pub = make_publisher();
  RawClient raw(pub->port());
  EXPECT_FALSE(raw.handshake("association", "not-the-key-0000000"));
  EXPECT_TRUE(raw.closed_by_peer());
  EXPECT_TRUE(pub_log.eventually_contains(
      "refused peer 'association' at 127.0.0.1:" + std::to_string(raw.local_port()) +
      ": authentication failed (wrong key)"));
  EXPECT_EQ(pub->stats().refused, 1u);
}

TEST_F(PubSub, PeerWithoutKeyIsRefused) {
  auto pub = make_publisher();
  // A peer that has no key can only send an empty (or made-up) MAC.
  RawClient raw(pub->port());
  v1::Hello hello;
  hello.set_node("association");
  hello.set_protocol_version(wire::kProtocolVersion);
  hello.set_client_nonce(random_nonce());
  raw.send(v1::HELLO, hello);
  auto challenge = raw.read_frame();
  ASSERT_TRUE(challenge.has_value());
  ASSERT_EQ(challenge->type, v1::AUTH_CHALLENGE);
  raw.send(v1::AUTH_RESPONSE, v1::AuthResponse{});
  auto result = raw.read_frame();
  ASSERT_TRUE(result.has_value());
  v1::AuthResult r;
  ASSERT_TRUE(r.ParseFromString(result->payload));
  EXPECT_FALSE(r.accepted());
  EXPECT_TRUE(raw.closed_by_peer());
  EXPECT_TRUE(pub_log.eventually_contains("refused peer 'association'"));
  // And our own API refuses to run without a key at all.
  EXPECT_THROW(make_subscriber(pub->port(), options_for("association", ""), {v1::SOUND_EVENT}),
               std::invalid_argument);
}

TEST_F(PubSub, UnknownNodeIsRefused) {
  auto o = options_for("attention");
  o.allowed_peers = {"motor", "viewer"};
  auto pub = make_publisher(o);
  auto sub =
      make_subscriber(pub->port(), options_for("intruder"), {v1::MOTOR_COMMAND}, "attention");
  sub->start();
  ASSERT_TRUE(pub_log.eventually_contains("unknown node 'intruder'"));
  ASSERT_TRUE(sub_log.eventually_contains("publisher refused us: unknown node 'intruder'"));
  EXPECT_EQ(pub->subscriber_count(), 0u);
  // A listed node on the same publisher is served.
  auto motor = make_subscriber(pub->port(), options_for("motor"), {v1::MOTOR_COMMAND}, "attention");
  motor->start();
  EXPECT_TRUE(wait_for([&] { return pub->subscriber_count(v1::MOTOR_COMMAND) == 1; }));
}

TEST_F(PubSub, SubscriberRefusesAPublisherThatIsNotTheExpectedNode) {
  // The motor node obeys only the configured attention node.
  auto pub = make_publisher(options_for("rogue"));
  auto sub = make_subscriber(pub->port(), options_for("motor"), {v1::MOTOR_COMMAND}, "attention");
  sub->start();
  ASSERT_TRUE(sub_log.eventually_contains(
      "publisher says it is 'rogue', the deployment expects 'attention'"));
  EXPECT_EQ(sub->stats().connects, 0u);
}

TEST_F(PubSub, SlowSubscriberLosesOldestFramesAndDoesNotStallOthers) {
  auto o = options_for("sound");
  o.max_queue_frames = 2000;
  auto pub = make_publisher(o);
  auto fast = make_subscriber(pub->port(), options_for("association"), {v1::SOUND_EVENT});
  auto slow = make_subscriber(pub->port(), options_for("viewer"), {v1::SOUND_EVENT});
  Inbox fast_inbox, slow_inbox;
  fast_inbox.attach(*fast);
  slow_inbox.attach(*slow);
  slow->set_paused(true);
  fast->start();
  slow->start();
  ASSERT_TRUE(wait_for([&] { return pub->subscriber_count(v1::SOUND_EVENT) == 2; }));
  // 50 000 events of ~1 kB (50 MB) overflow the paused peer's socket buffers (a few MB on
  // loopback) and its 2000-frame queue. The fast peer is given time to keep up every 1000 events
  // (half its queue), so it must lose nothing.
  const std::size_t n = 50'000;
  for (std::uint64_t i = 1; i <= n; ++i) {
    auto e = sound_event(i);
    for (int k = 0; k < 40; ++k) e.add_candidates()->set_azimuth_deg(k);
    pub->publish(e);
    if (i % 1000 == 0) {
      ASSERT_TRUE(wait_for([&] { return fast_inbox.size() >= i; }))
          << fast_inbox.size() << " of " << i;
    }
  }
  std::uint64_t slow_dropped = 0;
  for (const auto& p : pub->stats().peers)
    if (p.node == "viewer") slow_dropped = p.dropped;
  EXPECT_GT(slow_dropped, 0u);
  EXPECT_EQ(pub->stats().dropped, slow_dropped);
  EXPECT_TRUE(pub_log.contains("subscriber 'viewer' at 127.0.0.1"));
  EXPECT_TRUE(pub_log.contains("is not keeping up"));
  {
    std::lock_guard lock(fast_inbox.mu);
    ASSERT_EQ(fast_inbox.seqs.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(fast_inbox.seqs[i], i + 1);
  }
  // Unpaused, the slow one gets the newest events, with a gap where frames were dropped.
  slow->set_paused(false);
  ASSERT_TRUE(wait_for([&] {
    std::lock_guard lock(slow_inbox.mu);
    return !slow_inbox.seqs.empty() && slow_inbox.seqs.back() == n;
  }));
  std::lock_guard lock(slow_inbox.mu);
  EXPECT_LT(slow_inbox.seqs.size(), n);
  EXPECT_TRUE(std::is_sorted(slow_inbox.seqs.begin(), slow_inbox.seqs.end()));
}

TEST_F(PubSub, ReconnectsAfterThePublisherRestarts) {
  auto pub = make_publisher();
  const auto port = pub->port();
  auto sub = make_subscriber(port, options_for("association"), {v1::SOUND_EVENT});
  Inbox inbox;
  inbox.attach(*sub);
  std::atomic<int> ups{0}, downs{0};
  sub->on_connection([&](bool up) { (up ? ups : downs)++; });
  sub->start();
  ASSERT_TRUE(wait_for([&] { return pub->subscriber_count(v1::SOUND_EVENT) == 1; }));
  publish_until_received(*pub, inbox, 10);
  pub->stop();
  pub.reset();
  ASSERT_TRUE(wait_for([&] { return downs.load() == 1; }));
  auto o = options_for("sound");
  auto pub2 = std::make_unique<Publisher>(executor.context(), o, "127.0.0.1", port,
                                          clock::SteadyClock::instance(), pub_log.logger);
  pub2->start();
  ASSERT_TRUE(wait_for([&] { return pub2->subscriber_count(v1::SOUND_EVENT) == 1; }));
  for (std::uint64_t i = 1; i <= 10; ++i) pub2->publish(sound_event(100 + i));
  ASSERT_TRUE(wait_for([&] { return inbox.size() >= 20; }));
  EXPECT_EQ(ups.load(), 2);
  EXPECT_EQ(sub->stats().connects, 2u);
  std::lock_guard lock(inbox.mu);
  EXPECT_EQ(inbox.seqs.back(), 110u);
}

TEST_F(PubSub, SilentPeerIsDroppedAfterTheHeartbeatTimeout) {
  auto o = options_for("sound");
  o.heartbeat_timeout = milliseconds(300);
  auto pub = make_publisher(o);
  RawClient raw(pub->port());
  ASSERT_TRUE(raw.handshake("association", kKey, {v1::SOUND_EVENT}));
  ASSERT_TRUE(wait_for([&] { return pub->subscriber_count() == 1; }));
  // We never send a heartbeat: the publisher must give up on us.
  EXPECT_TRUE(raw.closed_by_peer());
  EXPECT_TRUE(pub_log.eventually_contains("silent for"));
  EXPECT_TRUE(wait_for([&] { return pub->subscriber_count() == 0; }));
}

TEST_F(PubSub, HandshakeTimeoutDropsAPeerThatSaysNothing) {
  auto o = options_for("sound");
  o.handshake_timeout = milliseconds(200);
  auto pub = make_publisher(o);
  RawClient raw(pub->port());
  EXPECT_TRUE(raw.closed_by_peer());
  EXPECT_TRUE(pub_log.eventually_contains("did not finish the handshake"));
}

TEST_F(PubSub, AnswersTimeSyncRequests) {
  auto pub = make_publisher();
  auto sub = make_subscriber(pub->port(), options_for("face"), {});
  std::mutex mu;
  std::vector<std::pair<v1::TimeSyncReply, clock::Nanos>> replies;
  sub->on_time_sync([&](const v1::TimeSyncReply& r, clock::Nanos t4) {
    std::lock_guard lock(mu);
    replies.emplace_back(r, t4);
  });
  sub->set_time_sync_interval(milliseconds(20));
  sub->start();
  ASSERT_TRUE(wait_for([&] {
    std::lock_guard lock(mu);
    return replies.size() >= 5;
  }));
  std::lock_guard lock(mu);
  for (const auto& [r, t4] : replies) {
    // Same clock on both sides here: the four stamps must be in causal order.
    EXPECT_LE(r.t1_ns(), r.t2_ns());
    EXPECT_LE(r.t2_ns(), r.t3_ns());
    EXPECT_LE(r.t3_ns(), t4);
  }
}

}  // namespace
}  // namespace sigtrack::transport

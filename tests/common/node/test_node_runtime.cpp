// The node runtime over real loopback TCP: clock sync with the master under a skewed, drifting
// clock; event stamping; the periodic status message.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>

#include "../../support/child_process.hpp"
#include "sigtrack/clock/skewed_clock.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/node/node_runtime.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::node {
namespace {

using namespace std::chrono_literals;

config::Deployment two_node_deployment(std::uint16_t master_port, std::uint16_t client_port) {
  const std::string yaml = fmt::format(R"(time_master: association
auth: {{key_env: SIGTRACK_TEST_KEY}}
clock_sync: {{interval_ms: 50, window_samples: 1200}}
nodes:
  association: {{host: 127.0.0.1, port: {}, subscribes: [sound]}}
  sound: {{host: 127.0.0.1, port: {}, subscribes: []}}
)",
                                       master_port, client_port);
  auto doc = config::load_config_string(yaml, "test-deployment");
  auto d = config::load_deployment(doc.root());
  doc.check_all_keys_used();
  return d;
}

std::shared_ptr<spdlog::logger> quiet(const std::string& name) {
  return std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::null_sink_mt>());
}

RuntimeSettings settings(const std::string& name, const config::Deployment& d,
                         clock::Clock* clk = nullptr) {
  RuntimeSettings s;
  s.node_name = name;
  s.deployment = d;
  s.key = "node-runtime-test-key";
  s.logger = quiet(name);
  s.clock = clk;
  return s;
}

bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!cond()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(NodeRuntime, ClientClockSyncsToTheMasterDespiteOffsetAndDrift) {
  const auto ports = testing::free_ports(2);
  const auto d = two_node_deployment(ports[0], ports[1]);
  auto& steady = clock::SteadyClock::instance();
  // The client's clock is 4.2 s behind and runs 200 ppm fast.
  clock::SkewedClock skewed(steady, -4'200'000'000LL, 200.0);
  NodeRuntime master(settings("association", d, &steady));
  NodeRuntime client(settings("sound", d, &skewed));
  master.start();
  master.publisher();  // the master answers time-sync requests on its port
  client.start();
  ASSERT_TRUE(wait_until([&] { return client.master_time(skewed.now_ns()).synced; }, 10s));
  // Loopback round trips are tens of microseconds: the bound soon shrinks well under a millisecond.
  ASSERT_TRUE(
      wait_until([&] { return client.master_time(skewed.now_ns()).uncertainty_ms < 0.5; }, 20s));
  const auto local = skewed.now_ns();
  const auto truth = steady.now_ns();
  const auto est = client.master_time(local);
  EXPECT_TRUE(est.synced);
  EXPECT_NEAR(static_cast<double>(est.master_ns - truth), 0.0, 1e6);
  EXPECT_LT(est.uncertainty_ms, 1.0);
  const auto status = client.status();
  EXPECT_TRUE(status.clock_synced());
  // Master minus local, which the drift keeps changing: compare with the clocks' own difference.
  const auto now_local = skewed.now_ns();
  const double true_offset_ms = static_cast<double>(steady.now_ns() - now_local) / 1e6;
  EXPECT_NEAR(status.clock_offset_ms(), true_offset_ms, 1.0);
  // The master is its own time base.
  EXPECT_EQ(master.master_time(123).master_ns, 123);
  EXPECT_TRUE(master.is_time_master());
  client.shutdown();
  master.shutdown();
}

TEST(NodeRuntime, StampsEventsAndPublishesStatus) {
  const auto ports = testing::free_ports(2);
  const auto d = two_node_deployment(ports[0], ports[1]);
  auto ms = settings("association", d);
  ms.status_interval = 50ms;
  NodeRuntime sound(settings("sound", d));
  NodeRuntime association(ms);
  sound.start();
  association.start();
  association.publisher();  // status goes out on the node's own port
  std::mutex mu;
  std::vector<std::uint64_t> seqs;
  std::vector<std::string> nodes;
  association.subscribe("sound", {v1::SOUND_EVENT},
                        [&](v1::MessageType, const std::string&, const auto& m) {
                          std::lock_guard lock(mu);
                          seqs.push_back(wire::header_of(m)->sequence());
                          nodes.push_back(wire::header_of(m)->node());
                        });
  std::atomic<int> statuses{0};
  sound.subscribe("association", {v1::NODE_STATUS},
                  [&](v1::MessageType, const std::string&, const auto& m) {
                    if (wire::header_of(m)->node() == "association") ++statuses;
                  });
  ASSERT_TRUE(
      wait_until([&] { return sound.publisher().subscriber_count(v1::SOUND_EVENT) == 1; }, 10s));
  for (int i = 0; i < 5; ++i) {
    v1::SoundEvent e;
    sound.publish_event(e, sound.clock().now_ns());
    EXPECT_EQ(e.header().node(), "sound");
    EXPECT_EQ(e.header().sequence(), static_cast<std::uint64_t>(i + 1));
  }
  ASSERT_TRUE(wait_until(
      [&] {
        std::lock_guard lock(mu);
        return seqs.size() == 5;
      },
      10s));
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(nodes.front(), "sound");
  EXPECT_TRUE(wait_until([&] { return statuses >= 2; }, 10s));
  association.shutdown();
  sound.shutdown();
}

// A sensor listens from listen(), before it publishes anything: a subscriber is connected by the
// time the first event goes out, and that event arrives. (Opened at the first publish, the port
// appeared only then, and a subscriber in reconnect back-off lost the first seconds of a scene.)
// A node that only subscribes (sig-probe, a bag) does not take its deployment port.
TEST(NodeRuntime, ListenBeforeTheFirstEventSoItReachesSubscribers) {
  const auto ports = testing::free_ports(2);
  const auto d = two_node_deployment(ports[0], ports[1]);
  NodeRuntime sound(settings("sound", d));
  NodeRuntime association(settings("association", d));
  sound.start();
  association.start();
  sound.listen();
  std::atomic<bool> connected{false};
  std::atomic<int> received{0};
  association.subscribe(
      "sound", {v1::SOUND_EVENT},
      [&](v1::MessageType, const std::string&, const auto&) { ++received; },
      [&](bool up) { connected = connected || up; });
  ASSERT_TRUE(wait_until([&] { return connected.load(); }, 10s))
      << "sound published nothing yet, and nobody could connect to it";
  ASSERT_TRUE(
      wait_until([&] { return sound.publisher().subscriber_count(v1::SOUND_EVENT) == 1; }, 10s));
  v1::SoundEvent e;
  sound.publish_event(e, sound.clock().now_ns());
  EXPECT_TRUE(wait_until([&] { return received == 1; }, 10s));
  association.shutdown();
  sound.shutdown();
}

TEST(NodeRuntime, StopIsRequestedAndAwaited) {
  const auto ports = testing::free_ports(2);
  const auto d = two_node_deployment(ports[0], ports[1]);
  NodeRuntime rt(settings("association", d));
  rt.start();
  EXPECT_FALSE(rt.wait_for_stop(10ms));
  std::thread t([&] { rt.request_stop(); });
  EXPECT_TRUE(rt.wait_for_stop(10s));
  t.join();
  rt.shutdown();
}

}  // namespace
}  // namespace sigtrack::node

// Issue 11, faults: "an unauthenticated client that tries to send motor commands is refused; the
// body does not move". sig-motor (sim backend) runs as a real process; the test plays the
// attackers with raw TCP and the common wire format (SIGT frames, protobuf payloads), never with
// the project's own transport, so that nothing of the handshake is done for them:
//   1. a raw client connects to sig-motor's own port, says hello as "attention" and sends motor
//      commands without the key (once before the hello, once after it with a forged response);
//   2. an impostor listens on the attention node's endpoint (where sig-motor takes its commands
//      from) without the key, and pushes motor commands at sig-motor's subscriber: straight away,
//      after a forged challenge, and after a forged "accepted" result;
//   3. a real publisher named "attention" holding a wrong key.
// Throughout, sig-motor's motor_state events (heard by an authenticated "viewer") show the body at
// 0 deg, and sig-motor's log names each refusal. Then the genuine attention node (right key)
// commands 30 deg and the body turns there: the same path is open to the right peer.
#include <gtest/gtest.h>
#include <poll.h>
#include <spdlog/sinks/null_sink.h>

#include <boost/asio.hpp>
#include <cmath>
#include <mutex>

#include "child_process.hpp"
#include "fault_support.hpp"
#include "sigtrack/config/deployment.hpp"
#include "sigtrack/node/node_runtime.hpp"
#include "sigtrack/transport/auth.hpp"
#include "sigtrack/wire/frame.hpp"
#include "sigtrack/wire/messages.hpp"
#include "temp_dir.hpp"

namespace sigtrack {
namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::TempDir;

// The attacker's target: 60 deg, far from the body's 0 deg start.
constexpr double kAttackYawDeg = 60.0;
constexpr double kGenuineYawDeg = 30.0;
// "Does not move": the sim potentiometer's 1 mV rms noise is 0.09 deg and one 12-bit ADC count is
// 0.073 deg (config/motor.yaml); 0.5 deg is > 5 sigma of noise plus a count. A turn towards 60 deg
// at up to 150 deg/s would pass 0.5 deg within one 20 ms state.
constexpr double kAtRestToleranceDeg = 0.5;

using faults::count_of;
using faults::wait_until;

std::string motor_command_frame(const std::string& header_node, double yaw_deg) {
  v1::MotorCommand c;
  c.mutable_header()->set_node(header_node);
  c.mutable_header()->set_sequence(1);
  c.set_target_yaw_deg(yaw_deg);
  return wire::encode_frame(v1::MOTOR_COMMAND, c);
}

// Blocking frame I/O with a deadline on a raw socket.
class RawPeer {
 public:
  explicit RawPeer(tcp::socket socket) : socket_(std::move(socket)) {}
  void send(const std::string& bytes) {
    boost::system::error_code ec;
    asio::write(socket_, asio::buffer(bytes), ec);  // the peer may already have hung up
  }
  // The next frame, or nullopt on a closed connection or after `timeout`.
  std::optional<wire::Frame> read(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (auto f = decoder_.next()) return f;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left <= 0ms) return std::nullopt;
      pollfd p{socket_.native_handle(), POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      std::array<char, 4096> buf{};
      boost::system::error_code ec;
      const auto n = socket_.read_some(asio::buffer(buf), ec);
      if (ec) return std::nullopt;
      decoder_.feed(std::string_view(buf.data(), n));
    }
  }
  // True once the other side has closed the connection (read returns EOF/reset within timeout).
  bool closed_by_peer(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{socket_.native_handle(), POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      std::array<char, 4096> buf{};
      boost::system::error_code ec;
      socket_.read_some(asio::buffer(buf), ec);
      if (ec) return true;
    }
    return false;
  }

 private:
  tcp::socket socket_;
  wire::FrameDecoder decoder_;
};

class UnauthenticatedMotor : public ::testing::Test {
 protected:
  void SetUp() override {
    dir.write("test.key", "faults-motor-test-key-0123456789abcdef\n");
    const auto ports = faults::free_ports(3);
    attention_port = ports[0];
    motor_port = ports[1];
    // Reconnect back-off capped at 300 ms so that sig-motor's subscriber comes back to the
    // impostor's endpoint quickly after each refusal.
    const auto yaml = fmt::format(R"(time_master: motor
auth: {{key_file: test.key}}
transport: {{reconnect_min_ms: 50, reconnect_max_ms: 300}}
nodes:
  attention: {{host: 127.0.0.1, port: {}, subscribes: []}}
  motor: {{host: 127.0.0.1, port: {}, subscribes: [attention]}}
  viewer: {{host: 127.0.0.1, port: {}, subscribes: [motor]}}
)",
                                  attention_port, motor_port, ports[2]);
    deployment_file = dir.write("deployment.yaml", yaml);
    deployment = config::load_deployment_file(deployment_file);
    key = config::load_shared_key(deployment.auth);
    viewer = runtime("viewer", key);
    viewer->subscribe("motor", {v1::MOTOR_STATE},
                      [&](v1::MessageType, const std::string&, const auto& m) {
                        std::lock_guard lock(mu);
                        states.push_back(static_cast<const v1::MotorState&>(m));
                      });
    viewer->start();
  }
  void TearDown() override { viewer->shutdown(); }

  std::unique_ptr<node::NodeRuntime> runtime(const std::string& name, const std::string& k) {
    node::RuntimeSettings s;
    s.node_name = name;
    s.deployment = deployment;
    s.key = k;
    s.logger =
        std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::null_sink_mt>());
    return std::make_unique<node::NodeRuntime>(s);
  }
  std::size_t state_count() {
    std::lock_guard lock(mu);
    return states.size();
  }
  std::optional<v1::MotorState> latest() {
    std::lock_guard lock(mu);
    if (states.empty()) return std::nullopt;
    return states.back();
  }
  // Every state from index `from` on shows the body at rest at 0 deg with the PWM off.
  void expect_at_rest_since(std::size_t from, const std::string& phase) {
    std::lock_guard lock(mu);
    ASSERT_GT(states.size(), from) << phase << ": no motor state heard";
    for (std::size_t i = from; i < states.size(); ++i) {
      EXPECT_NEAR(states[i].body_yaw_deg(), 0.0, kAtRestToleranceDeg) << phase << " state " << i;
      EXPECT_NE(states[i].target_yaw_deg(), kAttackYawDeg) << phase << " state " << i;
      EXPECT_EQ(states[i].pwm_duty(), 0.0) << phase << " state " << i;
    }
  }
  // A connection to sig-motor's own port.
  RawPeer connect_to_motor() {
    tcp::socket s(io);
    s.connect({asio::ip::make_address("127.0.0.1"), motor_port});
    return RawPeer(std::move(s));
  }
  // Waits for sig-motor's subscriber to connect to the impostor's listener and say hello.
  std::optional<std::pair<RawPeer, v1::Hello>> accept_motor(tcp::acceptor& acceptor) {
    pollfd p{acceptor.native_handle(), POLLIN, 0};
    if (::poll(&p, 1, 10'000) <= 0) return std::nullopt;
    RawPeer peer(acceptor.accept());
    auto f = peer.read(5s);
    if (!f || f->type != v1::HELLO) return std::nullopt;
    v1::Hello hello;
    hello.ParseFromString(f->payload);
    return std::make_pair(std::move(peer), hello);
  }

  TempDir dir{"faults-motor"};
  asio::io_context io;
  std::uint16_t attention_port = 0, motor_port = 0;
  std::filesystem::path deployment_file;
  config::Deployment deployment;
  std::string key;
  std::unique_ptr<node::NodeRuntime> viewer;
  std::mutex mu;
  std::vector<v1::MotorState> states;
};

TEST_F(UnauthenticatedMotor, CommandsWithoutTheKeyAreRefusedAndTheBodyStaysPut) {
  ChildProcess motor(
      "sig-motor",
      {"--deployment", deployment_file.string(), "--node.cycle_ms", "20", "--motor.backend", "sim"},
      dir.path(), "motor");
  ASSERT_TRUE(wait_until([&] { return state_count() >= 5; }, 20s)) << motor.err();
  const std::size_t first = state_count();

  // 1a. Commands before any hello: a protocol error, the connection is dropped.
  {
    auto peer = connect_to_motor();
    peer.send(motor_command_frame("attention", kAttackYawDeg));
    EXPECT_TRUE(peer.closed_by_peer(5s));
  }
  ASSERT_TRUE(motor.wait_for_log("expected a hello, got MOTOR_COMMAND", 5s)) << motor.err();

  // 1b. Hello as "attention", then a forged auth response (no key: random bytes), then commands.
  {
    auto peer = connect_to_motor();
    v1::Hello hello;
    hello.set_node("attention");
    hello.set_protocol_version(wire::kProtocolVersion);
    hello.set_client_nonce(transport::random_nonce());
    hello.add_topics(v1::MOTOR_STATE);
    peer.send(wire::encode_frame(v1::HELLO, hello));
    const auto challenge = peer.read(5s);
    ASSERT_TRUE(challenge.has_value());
    ASSERT_EQ(challenge->type, v1::AUTH_CHALLENGE);
    v1::AuthResponse forged;
    forged.set_client_mac(transport::random_nonce());  // 32 bytes, like an HMAC-SHA256
    peer.send(wire::encode_frame(v1::AUTH_RESPONSE, forged));
    for (int i = 0; i < 20; ++i) peer.send(motor_command_frame("attention", kAttackYawDeg));
    const auto result = peer.read(5s);
    ASSERT_TRUE(result.has_value());
    ASSERT_EQ(result->type, v1::AUTH_RESULT);
    v1::AuthResult r;
    r.ParseFromString(result->payload);
    EXPECT_FALSE(r.accepted());
    EXPECT_NE(r.reason().find("wrong key"), std::string::npos) << r.reason();
    EXPECT_TRUE(peer.closed_by_peer(5s));
  }
  ASSERT_TRUE(motor.wait_for_log("refused peer 'attention'", 5s)) << motor.err();

  // 2. An impostor on the attention node's endpoint, without the key.
  {
    tcp::acceptor impostor(io, {asio::ip::make_address("127.0.0.1"), attention_port});
    // 2a. Commands instead of a challenge.
    {
      auto c = accept_motor(impostor);
      ASSERT_TRUE(c.has_value()) << motor.err();
      EXPECT_EQ(c->second.node(), "motor");
      EXPECT_TRUE(c->second.client_nonce().size() == transport::kNonceBytes);
      for (int i = 0; i < 20; ++i) c->first.send(motor_command_frame("attention", kAttackYawDeg));
      EXPECT_TRUE(c->first.closed_by_peer(5s));
    }
    ASSERT_TRUE(motor.wait_for_log("expected a challenge, got MOTOR_COMMAND", 5s)) << motor.err();
    // 2b. A forged challenge (random MAC), then commands.
    {
      auto c = accept_motor(impostor);
      ASSERT_TRUE(c.has_value()) << motor.err();
      v1::AuthChallenge ch;
      ch.set_node("attention");
      ch.set_server_nonce(transport::random_nonce());
      ch.set_server_mac(transport::random_nonce());
      c->first.send(wire::encode_frame(v1::AUTH_CHALLENGE, ch));
      for (int i = 0; i < 20; ++i) c->first.send(motor_command_frame("attention", kAttackYawDeg));
      EXPECT_TRUE(c->first.closed_by_peer(5s));
    }
    ASSERT_TRUE(motor.wait_for_log("publisher failed authentication (wrong key)", 5s))
        << motor.err();
    // 2c. "Accepted" with no challenge at all, then commands.
    {
      auto c = accept_motor(impostor);
      ASSERT_TRUE(c.has_value()) << motor.err();
      v1::AuthResult ok;
      ok.set_accepted(true);
      c->first.send(wire::encode_frame(v1::AUTH_RESULT, ok));
      for (int i = 0; i < 20; ++i) c->first.send(motor_command_frame("attention", kAttackYawDeg));
      EXPECT_TRUE(c->first.closed_by_peer(5s));
    }
  }

  // 3. A real publisher called "attention" with the wrong key, commanding for a while.
  {
    auto wrong = runtime("attention", "not-the-deployment-key-0123456789");
    wrong->start();
    wrong->publisher();
    // sig-motor checks the impostor's challenge and finds it signed with another key (the second
    // such refusal; the first was 2b's).
    ASSERT_TRUE(wait_until(
        [&] { return count_of(motor.err(), "publisher failed authentication (wrong key)") >= 2; },
        10s))
        << motor.err();
    // Long enough for several reconnect attempts (back-off at most 300 ms) and 50 states.
    const std::size_t before = state_count();
    ASSERT_TRUE(wait_until(
        [&] {
          v1::MotorCommand c;
          c.set_target_yaw_deg(kAttackYawDeg);
          wrong->publish_event(c, wrong->clock().now_ns());
          return state_count() >= before + 50;
        },
        10s));
    EXPECT_EQ(wrong->publisher().subscriber_count(v1::MOTOR_COMMAND), 0u);
    wrong->shutdown();
  }

  // Through all of it the body stayed at 0 deg, and no command even reached the command gate
  // (refused_commands counts commands from authenticated but wrong peers).
  expect_at_rest_since(first, "under attack");
  ASSERT_TRUE(latest().has_value());
  EXPECT_EQ(latest()->refused_commands(), 0u);
  EXPECT_EQ(latest()->mode(), v1::MOTOR_IDLE);

  // The genuine attention node (right key) on the same endpoint: obeyed.
  auto attention = runtime("attention", key);
  attention->start();
  attention->publisher();
  ASSERT_TRUE(wait_until(
      [&] {
        v1::MotorCommand c;
        c.set_target_yaw_deg(kGenuineYawDeg);
        attention->publish_event(c, attention->clock().now_ns());
        const auto s = latest();
        // 1.2 deg: the dead band's exit (0.8 deg) plus noise; the turn itself ends within 1 s.
        return s && std::fabs(s->body_yaw_deg() - kGenuineYawDeg) < 1.2;
      },
      15s))
      << motor.err();
  attention->shutdown();

  motor.signal(SIGTERM);
  EXPECT_EQ(motor.wait(10s), 0) << motor.err();
}

}  // namespace
}  // namespace sigtrack

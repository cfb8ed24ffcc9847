// sig-attention in node mode: this test plays the association node (publishes stream snapshots)
// and the motor node (publishes motor states, subscribes to the commands); sig-attention answers
// every snapshot with a MOTOR_COMMAND on the focus, and stops cleanly on SIGTERM.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "../../support/test_node.hpp"

namespace sigtrack {
namespace {

namespace fs = std::filesystem;
using sigtrack::testing::ChildProcess;
using sigtrack::testing::TempDir;
using namespace std::chrono_literals;

TEST(SigAttentionNode, AnswersSnapshotsWithMotorCommands) {
  TempDir dir("attention-node");
  const auto ports = sigtrack::testing::free_ports(3);  // distinct
  std::size_t next_port = 0;
  const auto port = [&] { return std::to_string(ports.at(next_port++)); };
  const fs::path key = fs::path(std::getenv("SIGTRACK_SOURCE_DIR")) / "config/dev.key";
  const auto deployment = dir.write(
      "deployment.yaml",
      "time_master: association\nauth:\n  key_file: " + key.string() +
          "\nnodes:\n  attention: {host: 127.0.0.1, port: " + port() +
          ", subscribes: [association, motor]}\n  association: {host: 127.0.0.1, port: " + port() +
          ", subscribes: []}\n  motor: {host: 127.0.0.1, port: " + port() +
          ", subscribes: [attention]}\n");
  auto association = sigtrack::testing::test_node("association", deployment);
  auto motor = sigtrack::testing::test_node("motor", deployment);
  association->publisher();  // listen before sig-attention connects
  motor->publisher();
  std::mutex mu;
  std::vector<v1::MotorCommand> commands;
  motor->subscribe("attention", {v1::MOTOR_COMMAND},
                   [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                     std::lock_guard lock(mu);
                     commands.push_back(static_cast<const v1::MotorCommand&>(m));
                   });
  association->start();
  motor->start();

  ChildProcess attention("sig-attention", {"--deployment", deployment.string()}, dir.path(),
                         "attention");
  // Publish a snapshot (A's sound at 45 deg) and a motor state every 100 ms (the nodes' cycles)
  // until a command on stream 1 has come back.
  const auto has_focus = [&] {
    std::lock_guard lock(mu);
    for (const auto& c : commands)
      if (c.focus_stream_id() == 1) return true;
    return false;
  };
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!has_focus() && std::chrono::steady_clock::now() < deadline) {
    v1::StreamSnapshot s;
    auto* st = s.add_streams();
    st->set_id(1);
    st->set_kind(v1::STREAM_SOUND);
    st->set_azimuth_deg(45.0);
    st->set_state(v1::STREAM_ACTIVE);
    st->set_start_time_ns(0);
    st->set_last_event_time_ns(1'000'000'000);  // 1 s of events: an established stream
    association->publish_event(s, association->clock().now_ns());
    v1::MotorState ms;
    ms.set_body_yaw_deg(10.0);
    ms.set_mode(v1::MOTOR_TRACKING);
    motor->publish_event(ms, motor->clock().now_ns());
    std::this_thread::sleep_for(100ms);  // the publishing cycle, not a wait for a condition
  }
  ASSERT_TRUE(has_focus()) << attention.err();
  {
    std::lock_guard lock(mu);
    const auto& c = commands.back();
    EXPECT_EQ(c.header().node(), "attention");
    EXPECT_DOUBLE_EQ(c.target_yaw_deg(), 45.0);
    EXPECT_EQ(c.focus_class(), v1::MotorCommand::FOCUS_SOUND);
    EXPECT_NE(c.rule(), v1::MotorCommand::RULE_UNSPECIFIED);
    EXPECT_FALSE(c.reason().empty());
  }
  attention.signal(SIGTERM);
  ASSERT_EQ(attention.wait(20s), 0) << attention.err();
  EXPECT_NE(attention.err().find("focus 0 -> 1"), std::string::npos) << attention.err();
  motor->shutdown();
  association->shutdown();
}

}  // namespace
}  // namespace sigtrack

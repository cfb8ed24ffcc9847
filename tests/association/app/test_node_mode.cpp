// sig-association in node mode (issue 8): this test plays the sound node (sound events at body
// azimuth 30°) and the motor node (the body at 20°), over real TCP on loopback with the
// deployment's key; sig-association, the time master, publishes stream snapshots every 100 ms.
// A sound stream must appear at world azimuth 50°, an event older than the 200 ms delay window
// must be counted as too late, and SIGTERM must stop the node cleanly.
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

v1::SoundEvent sound_event(std::int64_t capture_ns) {
  v1::SoundEvent e;
  e.mutable_header()->set_capture_time_ns(capture_ns);
  e.set_f0_hz(150.0);
  e.set_frame_duration_ms(30.0);
  // The best at 30°, its grid neighbours alike: the refined peak is 30° exactly.
  for (const auto& [az, belief] : {std::pair{30.0, 0.9}, {25.0, 0.5}, {35.0, 0.5}}) {
    auto* c = e.add_candidates();
    c->set_azimuth_deg(az);
    c->set_belief(belief);
  }
  return e;
}

TEST(SigAssociationNode, PublishesWorldFrameStreamsAndCountsLateEvents) {
  TempDir dir("association-node");
  const auto ports = sigtrack::testing::free_ports(4);  // distinct
  std::size_t next_port = 0;
  const auto port = [&] { return std::to_string(ports.at(next_port++)); };
  const fs::path key = fs::path(std::getenv("SIGTRACK_SOURCE_DIR")) / "config/dev.key";
  const auto deployment =
      dir.write("deployment.yaml",
                "time_master: association\nauth:\n  key_file: " + key.string() +
                    "\nnodes:\n  association: {host: 127.0.0.1, port: " + port() +
                    ", subscribes: [sound, motor]}\n  sound: {host: 127.0.0.1, port: " + port() +
                    ", subscribes: []}\n  motor: {host: 127.0.0.1, port: " + port() +
                    ", subscribes: []}\n  viewer: {host: 127.0.0.1, port: " + port() +
                    ", subscribes: [association]}\n");
  auto sound = sigtrack::testing::test_node("sound", deployment);
  auto motor = sigtrack::testing::test_node("motor", deployment);
  auto viewer = sigtrack::testing::test_node("viewer", deployment);
  sound->publisher();  // listen before sig-association connects
  motor->publisher();
  std::mutex mu;
  std::vector<v1::StreamSnapshot> snapshots;
  viewer->subscribe("association", {v1::STREAM_SNAPSHOT},
                    [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
                      std::lock_guard lock(mu);
                      snapshots.push_back(static_cast<const v1::StreamSnapshot&>(m));
                    });
  sound->start();
  motor->start();
  viewer->start();

  ChildProcess association("sig-association", {"--deployment", deployment.string()}, dir.path(),
                           "association");
  const auto found = [&](bool& stream, bool& late) {
    std::lock_guard lock(mu);
    for (const auto& s : snapshots) {
      if (s.too_late_events() > 0) late = true;
      for (const auto& st : s.streams())
        if (st.kind() == v1::STREAM_SOUND && std::abs(st.azimuth_deg() - 50.0) < 0.5) stream = true;
    }
  };
  bool stream = false, late = false;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  int cycle = 0;
  while (!(stream && late) && std::chrono::steady_clock::now() < deadline) {
    const auto now = sound->clock().now_ns();
    v1::MotorState ms;
    ms.set_body_yaw_deg(20.0);
    ms.set_mode(v1::MOTOR_IDLE);
    motor->publish_event(ms, motor->clock().now_ns());
    auto e = sound_event(now);
    sound->publish_event(e, now);
    // Every tenth cycle, one event captured 1 s ago: outside the 200 ms delay window.
    if (++cycle % 10 == 0) {
      auto old = sound_event(now - 1'000'000'000);
      sound->publish_event(old, now - 1'000'000'000);
    }
    std::this_thread::sleep_for(30ms);  // the sound node's cycle, not a wait for a condition
    found(stream, late);
  }
  EXPECT_TRUE(stream) << "no sound stream at world 50 deg (body 30 + yaw 20)\n"
                      << association.err();
  EXPECT_TRUE(late) << "no too-late event counted\n" << association.err();
  association.signal(SIGTERM);
  ASSERT_EQ(association.wait(20s), 0) << association.err();
  viewer->shutdown();
  motor->shutdown();
  sound->shutdown();
}

}  // namespace
}  // namespace sigtrack

// sig-viewer live and headless (issue 10, "Outputs"): it subscribes to the nodes its deployment
// names, draws what they publish at a steady rate into a video, writes a PNG on SIGUSR1 and a
// final PNG when stopped with SIGTERM (exit 0).
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "../render/pixels.hpp"
#include "sigtrack/config/deployment.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/node/node_runtime.hpp"

namespace sigtrack::viewer {
namespace {

namespace fs = std::filesystem;
using sigtrack::testing::ChildProcess;
using sigtrack::testing::TempDir;
using namespace std::chrono_literals;

TEST(ViewerLive, SubscribesDrawsAndWritesPngOnSignal) {
  TempDir dir("viewer-live");
  const auto ports = sigtrack::testing::free_ports(2);
  const auto viewer_port = ports[0];
  const auto probe_port = ports[1];
  const fs::path key = fs::path(std::getenv("SIGTRACK_SOURCE_DIR")) / "config/dev.key";
  const auto deployment =
      dir.write("deployment.yaml",
                "time_master: viewer\nauth:\n  key_file: " + key.string() +
                    "\nnodes:\n  viewer: {host: 127.0.0.1, port: " + std::to_string(viewer_port) +
                    ", subscribes: [association]}\n  association: {host: 127.0.0.1, port: " +
                    std::to_string(probe_port) + ", subscribes: []}\n");

  // This test plays the association node: it publishes stream snapshots.
  node::RuntimeSettings rs;
  rs.node_name = "association";
  rs.deployment = config::load_deployment_file(deployment);
  rs.key = config::load_shared_key(rs.deployment.auth);
  rs.logger = node::make_node_logger("association", "warn");
  node::NodeRuntime association(std::move(rs));
  association.publisher();  // listen before the viewer connects
  association.start();

  ChildProcess viewer(
      "sig-viewer",
      {"--deployment", deployment.string(), "--no-window", "--video", (dir / "live.avi").string(),
       "--png-dir", (dir / "png").string(), "--duration", "60"},
      dir.path(), "viewer");
  ASSERT_TRUE(viewer.wait_for_log("subscribed to", 20s)) << viewer.err();

  const auto snapshot = [&] {
    v1::StreamSnapshot s;
    auto* st = s.add_streams();
    st->set_id(1);
    st->set_kind(v1::STREAM_SOUND);
    st->set_azimuth_deg(45.0);
    st->set_state(v1::STREAM_ACTIVE);
    association.publish_event(s, association.clock().now_ns());
  };
  // Publish every 100 ms (association's cycle) until the viewer has drawn a frame on request.
  bool signalled = false;
  const fs::path shot = dir / "png" / "viewer-000000.png";
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(shot) && std::chrono::steady_clock::now() < deadline) {
    snapshot();
    // Ask for a PNG once the snapshots have had time to arrive (a second of them).
    if (!signalled && std::chrono::steady_clock::now() - start > 1s) {
      viewer.signal(SIGUSR1);
      signalled = true;
    }
    std::this_thread::sleep_for(100ms);  // the publishing cycle, not a wait for a condition
  }
  ASSERT_TRUE(fs::exists(shot)) << viewer.err();
  viewer.signal(SIGTERM);
  ASSERT_EQ(viewer.wait(20s), 0) << viewer.err();
  association.shutdown();

  // The final picture has the published sound stream: dark at +45°, light at -45°.
  const cv::Mat final_png = cv::imread((dir / "png" / "final.png").string());
  ASSERT_FALSE(final_png.empty()) << viewer.err();
  RadarStyle radar;  // shipped config = the struct's defaults for the radar geometry
  EXPECT_LT(test::luminance(final_png.at<cv::Vec3b>(test::radar_pixel(radar, 45.0, 0.6))), 100);
  EXPECT_GT(test::luminance(final_png.at<cv::Vec3b>(test::radar_pixel(radar, -45.0, 0.6))), 180);

  // The video: redrawn at 10 Hz for the run (over a second); at least a few frames.
  cv::VideoCapture cap((dir / "live.avi").string());
  ASSERT_TRUE(cap.isOpened()) << viewer.err();
  EXPECT_GE(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 5);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), final_png.cols);
}

}  // namespace
}  // namespace sigtrack::viewer

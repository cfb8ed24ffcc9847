// The files shipped in config/: each parses, each node's parameter file names its node and its
// deployment, and the deployment files load and validate completely.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/config/deployment.hpp"

namespace sigtrack::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path config_dir() {
  const char* source = std::getenv("SIGTRACK_SOURCE_DIR");
  return fs::path(source != nullptr ? source : SIGTRACK_TEST_SOURCE_DIR) / "config";
}

std::vector<fs::path> yaml_files() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(config_dir())) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool is_deployment(const fs::path& file) {
  return file.filename().string().rfind("deployment", 0) == 0;
}

bool is_node_name(const std::string& name) {
  return std::find(std::begin(kNodeNames), std::end(kNodeNames), name) != std::end(kNodeNames);
}

TEST(ConfigFiles, EveryYamlFileParses) {
  const auto files = yaml_files();
  ASSERT_GE(files.size(), 10u) << "config/ should hold 8 node files and 2 deployments";
  for (const auto& file : files) {
    EXPECT_NO_THROW((void)load_config_file(file)) << file;
  }
}

TEST(ConfigFiles, EveryNodeFileNamesOneOfTheEightNodesAndItsDeployment) {
  std::set<std::string> seen;
  for (const auto& file : yaml_files()) {
    if (is_deployment(file)) continue;
    // The simulator's event-level settings are a tool's file, not a node's (sim/scene reads them).
    if (file.stem() == "sim-events") continue;
    SCOPED_TRACE(file.string());
    const auto doc = load_config_file(file);
    const Section node = doc.root().section("node");
    const auto name = node.required<std::string>("name");
    EXPECT_TRUE(is_node_name(name)) << name;
    EXPECT_EQ(file.stem().string(), name) << "a node's file is named after the node";
    seen.insert(name);
    EXPECT_GT(node.required_in_range<std::uint32_t>("cycle_ms", 1, 60'000), 0u);
    EXPECT_GT(node.required_in_range<std::uint32_t>("status_interval_ms", 1, 3'600'000), 0u);
    // The module's own section is there (its keys are read by the node, later).
    EXPECT_TRUE(doc.root().optional_section(name == "sound" ? "audition" : name).has_value());
    const fs::path deployment_file = node.required_path("deployment");
    const Deployment deployment = load_deployment_file(deployment_file);
    EXPECT_NE(deployment.find(name), nullptr) << name << " is not in " << deployment_file;
  }
  EXPECT_EQ(seen.size(), std::size(kNodeNames)) << "one parameter file per node";
}

TEST(ConfigFiles, DeploymentsLoadCompletely) {
  int deployments = 0;
  for (const auto& file : yaml_files()) {
    if (!is_deployment(file)) continue;
    SCOPED_TRACE(file.string());
    ++deployments;
    Deployment d;
    ASSERT_NO_THROW(d = load_deployment_file(file));  // includes check_all_keys_used()
    for (const auto name : kNodeNames) EXPECT_NE(d.find(name), nullptr) << name;
    EXPECT_EQ(d.time_master, "association");
    // The data flow of DESIGN.md's picture.
    const auto& association = d.find("association")->subscribes;
    for (const auto peer : {"sound", "face", "speaker", "stereo", "motor"}) {
      EXPECT_NE(std::find(association.begin(), association.end(), peer), association.end()) << peer;
    }
    EXPECT_EQ(d.find("motor")->subscribes, std::vector<std::string>{"attention"});
    const auto attention_subscribers = d.subscribers_of("attention");
    EXPECT_NE(std::find(attention_subscribers.begin(), attention_subscribers.end(), "motor"),
              attention_subscribers.end());
    EXPECT_EQ(d.find("viewer")->subscribes.size(), std::size(kNodeNames) - 1);
  }
  EXPECT_EQ(deployments, 2);
}

TEST(ConfigFiles, LocalDeploymentUsesTheDevelopmentKey) {
  const Deployment d = load_deployment_file(config_dir() / "deployment.yaml");
  for (const auto& node : d.nodes) EXPECT_EQ(node.host, "127.0.0.1") << node.name;
  const std::string key = load_shared_key(d.auth);
  EXPECT_GE(key.size(), kMinSharedKeyBytes);
  EXPECT_THAT(key, HasSubstr("development"));  // the key says what it is
}

TEST(ConfigFiles, CodeDefaultsAreTheShippedTransportSettings) {
  // deployment.hpp promises that leaving a transport key out means the shipped value.
  const Deployment d = load_deployment_file(config_dir() / "deployment.yaml");
  const TransportSettings defaults;
  EXPECT_EQ(d.transport.max_frame_bytes, defaults.max_frame_bytes);
  EXPECT_EQ(d.transport.max_queue_frames, defaults.max_queue_frames);
  EXPECT_EQ(d.transport.max_queue_bytes, defaults.max_queue_bytes);
  EXPECT_EQ(d.transport.heartbeat_interval_ms, defaults.heartbeat_interval_ms);
  EXPECT_EQ(d.transport.heartbeat_timeout_ms, defaults.heartbeat_timeout_ms);
  EXPECT_EQ(d.transport.reconnect_min_ms, defaults.reconnect_min_ms);
  EXPECT_EQ(d.transport.reconnect_max_ms, defaults.reconnect_max_ms);
  EXPECT_EQ(d.clock_sync.interval_ms, ClockSyncSettings{}.interval_ms);
  EXPECT_EQ(d.clock_sync.window_samples, ClockSyncSettings{}.window_samples);
}

TEST(ConfigFiles, TheKeyExampleHoldsNoKey) {
  AuthSettings auth;
  auth.key_file = config_dir() / "sigtrack.key.example";
  const auto e = testing::error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("holds no key"));
}

}  // namespace
}  // namespace sigtrack::config

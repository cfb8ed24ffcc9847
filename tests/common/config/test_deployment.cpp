// The deployment file: what it holds, what it refuses (with the offending line), and the shared
// key from a file or the environment.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "sigtrack/config/deployment.hpp"

namespace sigtrack::config {
namespace {

using testing::error_of;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::TempDir;

Deployment deployment_of(std::string_view text) {
  const auto doc = ConfigDocument::from_string(text, "deploy.yaml", "/etc/sig");
  Deployment d = load_deployment(doc.root());
  doc.check_all_keys_used();
  return d;
}

ConfigError deployment_error(std::string_view text) {
  return error_of([&] { (void)deployment_of(text); });
}

constexpr std::string_view kMinimal = R"(auth: {key_env: SIGTRACK_TEST_KEY}
nodes:
  sound: {host: 127.0.0.1, port: 7101, subscribes: [motor]}
  association: {host: 127.0.0.1, port: 7105, subscribes: [sound, motor]}
  motor: {host: 10.0.0.3, port: 7107}
)";

TEST(Deployment, ReadsNodesInFileOrderWithDefaults) {
  const Deployment d = deployment_of(kMinimal);
  ASSERT_EQ(d.nodes.size(), 3u);
  EXPECT_EQ(d.nodes[0].name, "sound");
  EXPECT_EQ(d.nodes[1].name, "association");
  EXPECT_EQ(d.nodes[2].name, "motor");
  EXPECT_EQ(d.nodes[2].host, "10.0.0.3");
  EXPECT_EQ(d.nodes[2].port, 7107);
  EXPECT_TRUE(d.nodes[2].subscribes.empty());
  EXPECT_EQ(d.nodes[1].subscribes, (std::vector<std::string>{"sound", "motor"}));
  EXPECT_EQ(d.time_master, "association");  // DESIGN.md's default
  EXPECT_EQ(d.auth.key_env, "SIGTRACK_TEST_KEY");
  EXPECT_TRUE(d.auth.key_file.empty());
  const TransportSettings defaults;
  EXPECT_EQ(d.transport.max_queue_frames, defaults.max_queue_frames);
  EXPECT_EQ(d.clock_sync.window_samples, ClockSyncSettings{}.window_samples);

  ASSERT_NE(d.find("motor"), nullptr);
  EXPECT_EQ(d.find("motor")->port, 7107);
  EXPECT_EQ(d.find("viewer"), nullptr);
  EXPECT_EQ(d.subscribers_of("motor"), (std::vector<std::string>{"sound", "association"}));
  EXPECT_TRUE(d.subscribers_of("association").empty());
}

TEST(Deployment, ReadsTransportClockSyncAndTimeMaster) {
  const Deployment d = deployment_of(R"(time_master: sound
auth: {key_file: keys/shared.key}
transport:
  max_frame_bytes: 65536
  max_queue_frames: 32
  max_queue_bytes: 1048576
  heartbeat_interval_ms: 100
  heartbeat_timeout_ms: 400
  reconnect_min_ms: 50
  reconnect_max_ms: 800
clock_sync: {interval_ms: 250, window_samples: 16}
nodes:
  sound: {host: localhost, port: 9000}
)");
  EXPECT_EQ(d.time_master, "sound");
  // Relative to the deployment file's folder.
  EXPECT_EQ(d.auth.key_file, std::filesystem::path("/etc/sig/keys/shared.key"));
  EXPECT_EQ(d.transport.max_frame_bytes, 65536u);
  EXPECT_EQ(d.transport.max_queue_frames, 32u);
  EXPECT_EQ(d.transport.max_queue_bytes, 1048576u);
  EXPECT_EQ(d.transport.heartbeat_interval_ms, 100u);
  EXPECT_EQ(d.transport.heartbeat_timeout_ms, 400u);
  EXPECT_EQ(d.transport.reconnect_min_ms, 50u);
  EXPECT_EQ(d.transport.reconnect_max_ms, 800u);
  EXPECT_EQ(d.clock_sync.interval_ms, 250u);
  EXPECT_EQ(d.clock_sync.window_samples, 16u);
}

TEST(DeploymentErrors, PortOutOfRange) {
  auto e = deployment_error(R"(auth: {key_env: K}
nodes:
  sound: {host: 127.0.0.1, port: 70000}
)");
  EXPECT_STREQ(e.what(),
               "deploy.yaml:3:34: key 'nodes.sound.port': expected a value in [1, 65535], got "
               "70000");
  e = deployment_error("auth: {key_env: K}\nnodes:\n  sound: {host: h, port: 0}\n");
  EXPECT_EQ(e.key(), "nodes.sound.port");
  EXPECT_EQ(e.line(), 3);
  e = deployment_error("auth: {key_env: K}\nnodes:\n  sound: {host: h, port: http}\n");
  EXPECT_THAT(e.what(), HasSubstr("expected an integer, got 'http'"));
}

TEST(DeploymentErrors, DuplicateNamesAndEndpoints) {
  auto e = deployment_error(R"(auth: {key_env: K}
nodes:
  sound: {host: h, port: 1}
  sound: {host: h, port: 2}
)");
  EXPECT_STREQ(e.what(),
               "deploy.yaml:4:3: key 'nodes.sound': duplicate key (first written on line 3)");
  e = deployment_error(R"(auth: {key_env: K}
nodes:
  sound: {host: h, port: 7101}
  face: {host: h, port: 7101}
)");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "nodes.face.port");
  EXPECT_THAT(e.what(), HasSubstr("h:7101 is already node 'sound''s endpoint"));
}

TEST(DeploymentErrors, SubscriptionsMustNameOtherNodesOnce) {
  auto e = deployment_error(R"(auth: {key_env: K}
nodes:
  sound: {host: h, port: 1}
  association: {host: h, port: 2, subscribes: [sound, sonud]}
)");
  EXPECT_STREQ(e.what(),
               "deploy.yaml:4:55: key 'nodes.association.subscribes[1]': 'sonud' is not a node of "
               "this deployment (nodes: sound, association)");
  e = deployment_error(R"(auth: {key_env: K}
nodes:
  sound: {host: h, port: 1, subscribes: [sound]}
)");
  EXPECT_EQ(e.key(), "nodes.sound.subscribes[0]");
  EXPECT_THAT(e.what(), HasSubstr("does not subscribe to itself"));
  e = deployment_error(R"(auth: {key_env: K}
nodes:
  a: {host: h, port: 1}
  b:
    host: h
    port: 2
    subscribes:
      - a
      - a
)");
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.key(), "nodes.b.subscribes[1]");
  EXPECT_THAT(e.what(), HasSubstr("'a' is listed twice"));
}

TEST(DeploymentErrors, TimeMasterMustBeANode) {
  const auto e = deployment_error(R"(time_master: asociation
auth: {key_env: K}
nodes:
  association: {host: h, port: 1}
)");
  EXPECT_STREQ(e.what(),
               "deploy.yaml:1:14: key 'time_master': 'asociation' is not a node of this "
               "deployment (nodes: association)");
  // Left out, it is "association", which this deployment lacks.
  const auto d = deployment_error("auth: {key_env: K}\nnodes:\n  sound: {host: h, port: 1}\n");
  EXPECT_STREQ(d.what(),
               "deploy.yaml: key 'time_master': 'association' is not a node of this deployment "
               "(nodes: sound)");
}

TEST(DeploymentErrors, ExactlyOneKeySource) {
  auto e = deployment_error(R"(nodes:
  association: {host: h, port: 1}
auth:
  key_file: k
  key_env: K
)");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "auth");
  EXPECT_THAT(e.what(), HasSubstr("set exactly one of key_file"));
  e = deployment_error("nodes:\n  association: {host: h, port: 1}\nauth: {}\n");
  EXPECT_THAT(e.what(), HasSubstr("set exactly one of key_file"));
  e = deployment_error("nodes:\n  association: {host: h, port: 1}\n");
  EXPECT_STREQ(e.what(), "deploy.yaml: key 'auth': required value missing");
}

TEST(DeploymentErrors, TransportConsistency) {
  const std::string head = "auth: {key_env: K}\nnodes: {association: {host: h, port: 1}}\n";
  auto e = deployment_error(head +
                            "transport:\n  heartbeat_interval_ms: 500\n"
                            "  heartbeat_timeout_ms: 500\n");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "transport.heartbeat_timeout_ms");
  EXPECT_THAT(e.what(), HasSubstr("must be longer than heartbeat_interval_ms (500 ms)"));
  e = deployment_error(head + "transport: {reconnect_min_ms: 1000, reconnect_max_ms: 10}\n");
  EXPECT_EQ(e.key(), "transport.reconnect_max_ms");
  e = deployment_error(head + "transport: {max_frame_bytes: 65536, max_queue_bytes: 4096}\n");
  EXPECT_EQ(e.key(), "transport.max_queue_bytes");
  e = deployment_error(head + "transport: {max_queue_frames: 0}\n");
  EXPECT_EQ(e.key(), "transport.max_queue_frames");
  e = deployment_error(head + "clock_sync: {window_samples: 0}\n");
  EXPECT_EQ(e.key(), "clock_sync.window_samples");
  e = deployment_error(head + "transport: {max_queue_frame: 10}\n");  // typo: an unknown key
  EXPECT_EQ(e.key(), "transport.max_queue_frame");
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'max_queue_frames'?"));
}

TEST(DeploymentErrors, NodesNeeded) {
  auto e = deployment_error("auth: {key_env: K}\nnodes: {}\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_THAT(e.what(), HasSubstr("at least one node"));
  e = deployment_error("auth: {key_env: K}\nnodes:\n  sound: {port: 1}\n");
  EXPECT_STREQ(e.what(), "deploy.yaml:3:3: key 'nodes.sound.host': required value missing");
}

TEST(Deployment, FileLoadAppliesOverrides) {
  TempDir dir;
  const auto file = dir.write("d.yaml", std::string(kMinimal));
  const Deployment d = load_deployment_file(
      file, parse_overrides({"--nodes.motor.port", "7200", "--time_master", "sound"}));
  EXPECT_EQ(d.find("motor")->port, 7200);
  EXPECT_EQ(d.time_master, "sound");
  const auto e = error_of([&] {
    (void)load_deployment_file(file, parse_overrides({"--nodes.motor.prot", "7200"}));
  });
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.key(), "nodes.motor.prot");
}

// ---------------------------------------------------------------------------------------------
// Shared key

constexpr std::string_view kKey = "0123456789abcdef-secret";

TEST(SharedKey, FromAFileRelativeToTheDeployment) {
  TempDir dir;
  dir.write("keys/shared.key", "# a comment\n\n  " + std::string(kKey) + "  \r\n");
  const auto deployment_file = dir.write(
      "d.yaml", "auth: {key_file: keys/shared.key}\nnodes: {association: {host: h, port: 1}}\n");
  const Deployment d = load_deployment_file(deployment_file);
  EXPECT_EQ(d.auth.key_file, dir.path() / "keys" / "shared.key");
  EXPECT_EQ(load_shared_key(d.auth), kKey);
}

TEST(SharedKey, FileErrorsNameTheFileNeverTheKey) {
  TempDir dir;
  AuthSettings auth;
  auth.key_file = dir.path() / "absent.key";
  auto e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_EQ(e.file(), auth.key_file.string());
  EXPECT_EQ(e.key(), "auth.key_file");
  EXPECT_THAT(e.what(), HasSubstr("key file not found"));

  auth.key_file = dir.write("short.key", "tooshort15bytes\n");  // 15 bytes
  e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("the key is 15 bytes; at least 16 are needed"));
  EXPECT_THAT(e.what(), Not(HasSubstr("tooshort")));

  auth.key_file = dir.write("comments.key", "# only\n\n# comments\n");
  e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("holds no key"));

  auth.key_file = dir.write("two.key", "first-line-key-0001\nsecond-line-key-002\n");
  e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("holds 2 key lines"));
  EXPECT_THAT(e.what(), Not(HasSubstr("line-key")));

  auth.key_file = dir.path();
  e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("not a regular file"));
}

TEST(SharedKey, FromTheEnvironment) {
  constexpr const char* kVar = "SIGTRACK_TEST_SHARED_KEY";
  AuthSettings auth;
  auth.key_env = kVar;

  ::unsetenv(kVar);
  auto e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_STREQ(e.what(),
               "environment: key 'auth.key_env': variable SIGTRACK_TEST_SHARED_KEY is not set");

  ::setenv(kVar, "", 1);
  e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("is empty"));

  ::setenv(kVar, "short-secret", 1);
  e = error_of([&] { (void)load_shared_key(auth); });
  EXPECT_THAT(e.what(), HasSubstr("holds 12 bytes; at least 16 are needed"));
  EXPECT_THAT(e.what(), Not(HasSubstr("short-secret")));

  ::setenv(kVar, std::string(kKey).c_str(), 1);
  EXPECT_EQ(load_shared_key(auth), kKey);
  ::unsetenv(kVar);
}

}  // namespace
}  // namespace sigtrack::config

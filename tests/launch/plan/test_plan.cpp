// The launch plan: the shipped launch files, and bad files refused with file:line:key.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "sigtrack/config/config.hpp"
#include "sigtrack/launch/launch_plan.hpp"
#include "temp_dir.hpp"

namespace {

using namespace sigtrack;
using sigtrack::testing::TempDir;
namespace fs = std::filesystem;

const fs::path kSource = LAUNCH_SOURCE_DIR;

launch::PlanDefaults defaults() {
  launch::PlanDefaults d;
  d.bin_dir = "/opt/sig/bin";
  d.config_dir = "/opt/sig/config";
  return d;
}

// Three nodes: two here, one on another host. Lines are counted in the tests below.
constexpr const char* kDeployment =
    "auth: {key_env: SIGTRACK_KEY}\n"                                             // 1
    "nodes:\n"                                                                    // 2
    "  sound:       {host: 127.0.0.1, port: 7101}\n"                              // 3
    "  face:        {host: 10.0.0.2, port: 7102}\n"                               // 4
    "  association: {host: 127.0.0.1, port: 7105, subscribes: [sound, face]}\n";  // 5

struct Files {
  TempDir dir{"launch-plan"};
  fs::path deployment = dir.write("deployment.yaml", kDeployment);
  fs::path launch(const std::string& text) const { return dir.write("launch.yaml", text); }
};

// Runs the loader and returns the ConfigError it must throw.
config::ConfigError load_error(const fs::path& launch_file,
                               const std::vector<config::Override>& overrides = {}) {
  try {
    launch::load_launch_plan(launch_file, defaults(), {}, overrides);
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << launch_file;
  return config::ConfigError("", 0, 0, "", "");
}

TEST(LaunchPlan, LocalFileStartsTheEightNodesOfTheLoopbackDeployment) {
  const auto plan = launch::load_launch_plan(kSource / "deploy/launch-local.yaml", defaults());
  EXPECT_EQ(plan.deployment_file, (kSource / "config/deployment.yaml").lexically_normal());
  const std::vector<std::string> eight{"sound",       "face",      "speaker", "stereo",
                                       "association", "attention", "motor",   "viewer"};
  ASSERT_EQ(plan.nodes.size(), eight.size());
  for (std::size_t i = 0; i < eight.size(); ++i) {
    const auto& n = plan.nodes[i];
    EXPECT_EQ(n.name, eight[i]);
    EXPECT_TRUE(n.enabled);
    EXPECT_TRUE(plan.host_of(n).local) << n.name;
    EXPECT_EQ(n.host, "127.0.0.1");
    EXPECT_EQ(n.program, "/opt/sig/bin/sig-" + eight[i]);
  }
  // Ports from config/deployment.yaml: sound 7101 ... viewer 7108.
  EXPECT_EQ(plan.find("sound")->port, 7101);
  EXPECT_EQ(plan.find("viewer")->port, 7108);
  // ${CONFIG_DIR} is the local config dir.
  const auto& sound_args = plan.find("sound")->args;
  ASSERT_EQ(sound_args.size(), 2u);
  EXPECT_EQ(sound_args[1], "sim:/opt/sig/config/scenes/paper2-two-speakers.yaml");
  EXPECT_EQ(plan.host_of(*plan.find("sound")).config_dir, "/opt/sig/config");
  EXPECT_EQ(launch::select_nodes(plan, {}).size(), 8u);
}

TEST(LaunchPlan, LanFilePutsEachNodeOnThePapersHost) {
  const auto plan = launch::load_launch_plan(kSource / "deploy/launch-lan.yaml", defaults());
  // config/deployment-lan.yaml: audition host .11, vision host .12, the rest on .10.
  const std::map<std::string, std::string> where{
      {"sound", "192.168.10.11"},  {"speaker", "192.168.10.11"},     {"face", "192.168.10.12"},
      {"stereo", "192.168.10.12"}, {"association", "192.168.10.10"}, {"attention", "192.168.10.10"},
      {"motor", "192.168.10.10"},  {"viewer", "192.168.10.10"}};
  ASSERT_EQ(plan.nodes.size(), where.size());
  for (const auto& n : plan.nodes) {
    EXPECT_EQ(n.host, where.at(n.name)) << n.name;
    const auto& host = plan.host_of(n);
    EXPECT_FALSE(host.local) << n.name;
    EXPECT_EQ(host.ssh_destination, "sigtrack@" + where.at(n.name));
    EXPECT_EQ(host.deployment, "/etc/sigtrack/deployment-lan.yaml");
    EXPECT_EQ(n.program, "/usr/bin/sig-" + n.name);  // the installed package
  }
  // The viewer is disabled in the file: not started unless asked for by name.
  const auto enabled = launch::select_nodes(plan, {});
  EXPECT_EQ(enabled.size(), 7u);
  for (const auto* n : enabled) EXPECT_NE(n->name, "viewer");
  const auto only = launch::select_nodes(plan, {"viewer", "sound"});
  ASSERT_EQ(only.size(), 2u);
  EXPECT_EQ(only[0]->name, "sound");  // file order, not --only order
  EXPECT_EQ(only[1]->name, "viewer");
  EXPECT_THROW(launch::select_nodes(plan, {"sond"}), std::invalid_argument);
}

TEST(LaunchPlan, SettingsPathsAndOverrides) {
  Files f;
  const auto file = f.launch(
      "deployment: deployment.yaml\n"
      "supervisor: {restart: always, restart_initial_ms: 20, restart_max_ms: 80, "
      "max_restarts: 4, stop_timeout_ms: 300, no_restart_exit_codes: [2, 64]}\n"
      "hosts:\n"
      "  - {address: 10.0.0.2, ssh: robot@vision, ssh_program: fake-ssh, bin_dir: /srv/build/bin}\n"
      "nodes:\n"
      "  sound: {executable: tools/my-sound, args: ['--input', 'file:${LAUNCH_DIR}/a.wav']}\n"
      "  face: {args: [--x]}\n"
      "  association: {enable: false}\n");
  const auto plan =
      launch::load_launch_plan(file, defaults(), {}, {{"supervisor.max_restarts", "3"}});
  EXPECT_EQ(plan.supervisor.restart, launch::RestartMode::kAlways);
  EXPECT_EQ(plan.supervisor.restart_initial_ms, 20u);
  EXPECT_EQ(plan.supervisor.restart_max_ms, 80u);
  EXPECT_EQ(plan.supervisor.max_restarts, 3u);  // the override wins over the file's 4
  EXPECT_EQ(plan.supervisor.stop_timeout_ms, 300u);
  EXPECT_EQ(plan.supervisor.no_restart_exit_codes, (std::vector<int>{2, 64}));
  // Keys left out keep the documented defaults.
  EXPECT_EQ(plan.supervisor.restart_factor, 2.0);

  const auto& sound = *plan.find("sound");
  EXPECT_EQ(sound.program, (f.dir.path() / "tools/my-sound").string());  // beside the file
  EXPECT_EQ(sound.args[1], "file:" + f.dir.path().string() + "/a.wav");
  const auto& face = *plan.find("face");
  EXPECT_EQ(face.program, "/srv/build/bin/sig-face");  // a build tree on the remote host
  EXPECT_EQ(plan.host_of(face).ssh_program, "fake-ssh");
  EXPECT_FALSE(plan.find("association")->enabled);

  // --deployment replaces the file's.
  TempDir other("launch-plan-other");
  const auto other_deployment = other.write("d.yaml", kDeployment);
  const auto plan2 = launch::load_launch_plan(file, defaults(), other_deployment);
  EXPECT_EQ(plan2.deployment_file, other_deployment);
}

TEST(LaunchPlan, NodeTheDeploymentDoesNotHaveIsRefusedAtItsLine) {
  Files f;
  const auto file = f.launch(
      "deployment: deployment.yaml\n"  // 1
      "nodes:\n"                       // 2
      "  sound: {}\n"                  // 3
      "  sund: {}\n");                 // 4
  const auto e = load_error(file);
  EXPECT_EQ(e.file(), file.string());
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("'sund' is not a node of the deployment"), std::string::npos)
      << e.what();
}

TEST(LaunchPlan, RemoteHostWithoutSshIsRefusedAtTheNode) {
  Files f;
  const auto file = f.launch(
      "deployment: deployment.yaml\n"  // 1
      "nodes:\n"                       // 2
      "  sound: {}\n"                  // 3
      "  face: {}\n");                 // 4: its host 10.0.0.2 is not this machine
  const auto e = load_error(file);
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("host '10.0.0.2', which is not this machine"),
            std::string::npos)
      << e.what();
}

TEST(LaunchPlan, TypoInAKeyIsRefusedAtItsLine) {
  Files f;
  const auto file = f.launch(
      "deployment: deployment.yaml\n"         // 1
      "nodes:\n"                              // 2
      "  sound: {exectuable: sig-sound}\n");  // 3
  const auto e = load_error(file);
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("exectuable"), std::string::npos) << e.what();
}

TEST(LaunchPlan, BadValuesAreRefusedAtTheirLines) {
  Files f;
  {
    const auto e =
        load_error(f.launch("deployment: deployment.yaml\n"
                            "supervisor:\n"
                            "  restart_initial_ms: 1000\n"
                            "  restart_max_ms: 10\n"  // 4: below the initial wait
                            "nodes: {sound: {}}\n"));
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_EQ(e.key(), "supervisor.restart_max_ms");
  }
  {
    const auto e =
        load_error(f.launch("deployment: deployment.yaml\n"
                            "supervisor: {restart: sometimes}\n"  // 2
                            "nodes: {sound: {}}\n"));
    EXPECT_EQ(e.line(), 2) << e.what();
  }
  {
    const auto e =
        load_error(f.launch("deployment: deployment.yaml\n"
                            "hosts:\n"
                            "  - address: 10.0.0.2\n"  // 3: neither ssh nor local
                            "nodes: {face: {}}\n"));
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("neither"), std::string::npos) << e.what();
  }
  {
    const auto e =
        load_error(f.launch("deployment: deployment.yaml\n"
                            "hosts: [{address: 10.0.0.2, ssh: r@v}]\n"
                            "nodes:\n"
                            "  face: {args: [--input, 'sim:${CONFIG_DIR}/x.yaml']}\n"));  // 4
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("no config_dir"), std::string::npos) << e.what();
  }
  {
    const auto e = load_error(f.launch("nodes: {sound: {}}\n"));
    EXPECT_NE(std::string(e.what()).find("deployment"), std::string::npos) << e.what();
  }
}

TEST(LaunchPlan, ErrorInTheDeploymentFileNamesThatFileAndLine) {
  Files f;
  const auto bad = f.dir.write("bad-deployment.yaml",
                               "auth: {key_env: K}\n"
                               "nodes:\n"
                               "  sound: {host: 127.0.0.1, port: 70000}\n");  // 3: > 65535
  const auto e = load_error(f.launch("deployment: bad-deployment.yaml\nnodes: {sound: {}}\n"));
  EXPECT_EQ(e.file(), bad.string());
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_EQ(e.key(), "nodes.sound.port");
}

}  // namespace

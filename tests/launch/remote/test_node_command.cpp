// Command lines of the nodes: shell quoting, the local and the ssh command, and the remote
// wrapper run the way sshd runs it (the words after the destination joined by spaces, given to
// `sh -c`), so quoting, the exit status and the stop on end of input are checked for real.
#include <gtest/gtest.h>
#include <signal.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <functional>
#include <thread>

#include "child_process.hpp"
#include "sigtrack/launch/node_command.hpp"
#include "sigtrack/launch/supervisor.hpp"
#include "temp_dir.hpp"

namespace {

using namespace sigtrack;
using launch::ChildState;
using launch::shell_quote;
using sigtrack::testing::TempDir;

const std::string kChild = LAUNCH_TEST_CHILD;

bool await(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

// A plan by hand: `sound` here, `face` on a remote host.
launch::LaunchPlan two_host_plan() {
  launch::LaunchPlan plan;
  plan.launch_file = "/etc/sigtrack/launch.yaml";
  plan.deployment_file = "/etc/sigtrack/deployment.yaml";
  plan.supervisor.stop_timeout_ms = 1500;
  launch::HostAccess here;
  here.address = "127.0.0.1";
  here.local = true;
  here.bin_dir = "/opt/sig/bin";
  here.config_dir = "/opt/sig/config";
  launch::HostAccess vision;
  vision.address = "192.168.10.12";
  vision.ssh_destination = "sigtrack@sig-vision";
  vision.ssh_options = {"-o", "BatchMode=yes"};
  vision.config_dir = "/usr/share/sigtrack/config";
  vision.deployment = "/srv/sig deployment.yaml";  // a space: must survive the remote shell
  plan.hosts = {here, vision};
  launch::LaunchNode sound;
  sound.name = "sound";
  sound.program = "/opt/sig/bin/sig-sound";
  sound.args = {"--input", "alsa:sigtrack_mics"};
  sound.host = "127.0.0.1";
  sound.port = 7101;
  sound.host_index = 0;
  launch::LaunchNode face;
  face.name = "face";
  face.program = "/usr/bin/sig-face";
  face.args = {"--input", "v4l2:/dev/video0"};
  face.host = "192.168.10.12";
  face.port = 7102;
  face.host_index = 1;
  plan.nodes = {sound, face};
  return plan;
}

TEST(ShellQuote, LeavesPlainWordsAndQuotesTheRest) {
  EXPECT_EQ(shell_quote("sig-sound"), "sig-sound");
  EXPECT_EQ(shell_quote("sim:/a/b_c.yaml"), "sim:/a/b_c.yaml");
  EXPECT_EQ(shell_quote("--node.cycle_ms=20"), "--node.cycle_ms=20");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(shell_quote("*"), "'*'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("a\nb"), "'a\nb'");
}

TEST(NodeCommand, LocalNodeRunsItsProgramWithTheCommonArguments) {
  const auto plan = two_host_plan();
  const auto spec = launch::node_process(plan, plan.nodes[0]);
  EXPECT_EQ(spec.name, "sound");
  EXPECT_EQ(spec.argv, (std::vector<std::string>{"/opt/sig/bin/sig-sound", "--deployment",
                                                 "/etc/sigtrack/deployment.yaml", "--name", "sound",
                                                 "--input", "alsa:sigtrack_mics"}));
  ASSERT_EQ(spec.env.size(), 1u);
  EXPECT_EQ(spec.env[0].first, "SIGTRACK_CONFIG_DIR");
  EXPECT_EQ(spec.env[0].second, "/opt/sig/config");
  EXPECT_FALSE(spec.stop_by_closing_stdin);
}

TEST(NodeCommand, RemoteNodeRunsThroughSshWithTheWrapper) {
  const auto plan = two_host_plan();
  const auto spec = launch::node_process(plan, plan.nodes[1]);
  ASSERT_GE(spec.argv.size(), 10u);
  const std::vector<std::string> head(spec.argv.begin(), spec.argv.begin() + 10);
  EXPECT_EQ(head, (std::vector<std::string>{"ssh", "-o", "BatchMode=yes", "-T",
                                            "sigtrack@sig-vision", "--", "exec", "sh", "-c",
                                            shell_quote(launch::remote_wrapper_script(1500))}));
  const std::vector<std::string> tail(spec.argv.begin() + 10, spec.argv.end());
  EXPECT_EQ(tail, (std::vector<std::string>{
                      "sigtrack-face", "env", "SIGTRACK_CONFIG_DIR=/usr/share/sigtrack/config",
                      "/usr/bin/sig-face", "--deployment", "'/srv/sig deployment.yaml'", "--name",
                      "face", "--input", "v4l2:/dev/video0"}));
  EXPECT_TRUE(spec.stop_by_closing_stdin);
  // The wrapper escalates to SIGKILL after the plan's stop timeout, in seconds for sleep(1).
  EXPECT_NE(launch::remote_wrapper_script(1500).find("sleep 1.500"), std::string::npos);
}

TEST(NodeCommand, DescribePlanNamesHostsAndCommands) {
  const auto plan = two_host_plan();
  const auto text = launch::describe_plan(plan, {&plan.nodes[0], &plan.nodes[1]});
  EXPECT_NE(text.find("local 127.0.0.1:7101"), std::string::npos) << text;
  EXPECT_NE(text.find("ssh sigtrack@sig-vision (192.168.10.12:7102)"), std::string::npos) << text;
  EXPECT_NE(text.find("/usr/bin/sig-face --deployment '/srv/sig deployment.yaml'"),
            std::string::npos)
      << text;
}

// What sshd does with the words after the destination: one string, run by the user's shell.
launch::ProcessSpec as_sshd_would_run(const std::string& name, const std::vector<std::string>& argv,
                                      std::uint32_t stop_timeout_ms) {
  const auto words =
      launch::remote_command_words(argv, {{"SIGTRACK_CONFIG_DIR", "/c d"}}, name, stop_timeout_ms);
  std::string joined;
  for (const auto& w : words) joined += (joined.empty() ? "" : " ") + w;
  launch::ProcessSpec spec;
  spec.name = name;
  spec.argv = {"/bin/sh", "-c", joined};
  spec.stop_by_closing_stdin = true;
  return spec;
}

struct WrapperRun {
  TempDir dir{"remote-wrapper"};
  std::unique_ptr<launch::Supervisor> sup;
  std::thread thread;
  launch::SupervisorResult result;
  std::atomic<bool> done{false};
  WrapperRun(launch::SupervisorSettings s, launch::ProcessSpec spec) {
    s.status_interval_ms = 0;
    sup = std::make_unique<launch::Supervisor>(
        s, std::vector<launch::ProcessSpec>{spec}, dir.path(),
        std::make_shared<spdlog::logger>("t", std::make_shared<spdlog::sinks::null_sink_mt>()));
    thread = std::thread([this] {
      result = sup->run();
      done = true;
    });
  }
  ~WrapperRun() {
    sup->request_stop();
    thread.join();
  }
  std::string log(const std::string& name) const {
    return sigtrack::testing::read_file(sup->log_path(name));
  }
};

TEST(RemoteWrapper, ArgumentsArriveIntactAndEndOfInputStopsTheNode) {
  launch::SupervisorSettings s;
  s.stop_timeout_ms = 10'000;  // the wrapper must stop the node well before this
  WrapperRun run(
      s, as_sshd_would_run(
             "face", {kChild, "a b", "it's", "$HOME", "*", "", "--term-exit-code", "0"}, 10'000));
  ASSERT_TRUE(await([&] { return run.log("face").find("ready") != std::string::npos; }));
  // Each argument exactly as given: no splitting, no expansion, the empty one kept.
  EXPECT_NE(run.log("face").find("args: [a b] [it's] [$HOME] [*] []\n"), std::string::npos)
      << run.log("face");
  const auto t0 = std::chrono::steady_clock::now();
  run.sup->request_stop();  // closes the wrapper's stdin, as a closed ssh channel would
  ASSERT_TRUE(await([&] { return run.done.load(); }));
  // Stopped by the wrapper's SIGTERM (the node says so), not by the supervisor's timeout.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_NE(run.log("face").find("got SIGTERM, exit 0"), std::string::npos) << run.log("face");
  const auto& c = run.result.children.at(0);
  EXPECT_EQ(c.state, ChildState::kStopped);
  ASSERT_TRUE(c.last_exit.has_value());
  EXPECT_TRUE(c.last_exit->success()) << c.last_exit->describe();
}

TEST(RemoteWrapper, NodeExitStatusComesBackThroughTheWrapper) {
  launch::SupervisorSettings s;
  s.max_restarts = 0;
  WrapperRun run(
      s, as_sshd_would_run("sound", {kChild, "--exit-after-ms", "0", "--exit-code", "3"}, 1000));
  ASSERT_TRUE(await([&] { return run.done.load(); }));
  const auto& c = run.result.children.at(0);
  EXPECT_EQ(c.state, ChildState::kGaveUp);  // max_restarts 0: a failure is final
  ASSERT_TRUE(c.last_exit.has_value());
  EXPECT_EQ(c.last_exit->code, 3);
  EXPECT_FALSE(c.last_exit->signaled);
}

TEST(RemoteWrapper, NodeIgnoringSigtermIsKilledByTheWrapperAfterTheTimeout) {
  launch::SupervisorSettings s;
  s.stop_timeout_ms = 15'000;  // the local side waits; the remote wrapper escalates first
  WrapperRun run(s, as_sshd_would_run("stereo", {kChild, "--ignore-term"}, 200));
  ASSERT_TRUE(await([&] { return run.log("stereo").find("ready") != std::string::npos; }));
  run.sup->request_stop();
  ASSERT_TRUE(await([&] { return run.done.load(); }));
  const auto& c = run.result.children.at(0);
  ASSERT_TRUE(c.last_exit.has_value());
  // The wrapper's exit status is the shell's for a node killed by SIGKILL: 128 + 9.
  EXPECT_EQ(c.last_exit->code, 128 + SIGKILL) << c.last_exit->describe();
}

}  // namespace

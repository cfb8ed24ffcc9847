// sig-launch as a process: `plan`, `up` with stand-in nodes (launch_test_child), Ctrl-C and
// SIGTERM, exit statuses, the run folder's logs, a crashing node's restart counts, and a
// "remote" node through a stand-in ssh client that runs the remote command the way sshd does.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <thread>

#include "child_process.hpp"
#include "temp_dir.hpp"

namespace {

using sigtrack::testing::ChildProcess;
using sigtrack::testing::read_file;
using sigtrack::testing::TempDir;
using std::chrono::milliseconds;
namespace fs = std::filesystem;

const std::string kChild = LAUNCH_TEST_CHILD;
constexpr auto kTimeout = milliseconds(30'000);  // shared 2-core machine: generous, awaited

bool await(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return condition();
}

// The pids a node log reports ("test-child pid=N ready").
std::vector<int> child_pids(const std::string& log) {
  std::vector<int> pids;
  const std::regex re("test-child pid=([0-9]+) ready");
  for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it) {
    pids.push_back(std::stoi((*it)[1]));
  }
  return pids;
}

// Not running: gone, or (if whoever inherited it has not reaped it yet) a zombie.
bool not_running(int pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return true;
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z';
}

struct LaunchFixture {
  TempDir dir{"sig-launch"};
  fs::path run_dir = dir / "run";
  fs::path deployment = dir.write("deployment.yaml",
                                  "auth: {key_env: SIGTRACK_KEY}\n"
                                  "time_master: polite\n"
                                  "nodes:\n"
                                  "  polite:   {host: 127.0.0.1, port: 7201}\n"
                                  "  stubborn: {host: 127.0.0.1, port: 7202}\n"
                                  "  crasher:  {host: 127.0.0.1, port: 7203}\n"
                                  "  far:      {host: 10.9.9.9, port: 7204}\n");
  // A stand-in ssh: drops its options and the destination up to "--", then runs the rest
  // through the shell as one string, as sshd does.
  fs::path fake_ssh = [this] {
    const auto p = dir.write("fake-ssh",
                             "#!/bin/sh\n"
                             "while [ $# -gt 0 ] && [ \"$1\" != -- ]; do shift; done\n"
                             "shift\n"
                             "exec /bin/sh -c \"$*\"\n");
    fs::permissions(p, fs::perms::owner_all);
    return p;
  }();

  fs::path launch(const std::string& nodes) const {
    return dir.write("launch.yaml",
                     "deployment: deployment.yaml\n"
                     "supervisor: {restart_initial_ms: 50, restart_max_ms: 200, max_restarts: 2,\n"
                     "             stop_timeout_ms: 400, status_interval_ms: 200}\n"
                     "hosts:\n"
                     "  - {address: 10.9.9.9, ssh: robot@far, ssh_program: " +
                         fake_ssh.string() +
                         "}\n"
                         "nodes:\n" +
                         nodes);
  }
  std::string node(const std::string& name, const std::string& args) const {
    return "  " + name + ": {executable: " + kChild + ", args: [" + args + "]}\n";
  }
  std::string log(const std::string& name) const { return read_file(run_dir / (name + ".log")); }
};

TEST(SigLaunch, HelpNamesTheSubcommands) {
  TempDir dir("sig-launch-help");
  ChildProcess p("sig-launch", {"--help"}, dir.path(), "help");
  ASSERT_EQ(p.wait(kTimeout), 0);
  EXPECT_NE(p.out().find("up"), std::string::npos);
  EXPECT_NE(p.out().find("plan"), std::string::npos);
}

TEST(SigLaunch, PlanPrintsWhatRunsWhere) {
  LaunchFixture s;
  const auto file = s.launch(s.node("polite", "--x") + "  far: {args: ['a b']}\n");
  ChildProcess p("sig-launch", {"--launch", file.string(), "plan"}, s.dir.path(), "plan");
  ASSERT_EQ(p.wait(kTimeout), 0) << p.err();
  const auto out = p.out();
  EXPECT_NE(out.find("polite       local 127.0.0.1:7201"), std::string::npos) << out;
  EXPECT_NE(out.find(kChild + " --deployment " + s.deployment.string() + " --name polite --x"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("far          ssh robot@far (10.9.9.9:7204)"), std::string::npos) << out;
  EXPECT_NE(out.find("sig-far --deployment " + s.deployment.string() + " --name far 'a b'"),
            std::string::npos)
      << out;
}

TEST(SigLaunch, CtrlCStopsEveryNodeAndExitsZero) {
  LaunchFixture s;
  const auto file = s.launch(s.node("polite", "") + s.node("stubborn", "--ignore-term") +
                             "  far: {executable: " + kChild + "}\n");
  ChildProcess p("sig-launch", {"--launch", file.string(), "up", "--run-dir", s.run_dir.string()},
                 s.dir.path(), "up");
  ASSERT_TRUE(await([&] {
    return s.log("polite").find("ready") != std::string::npos &&
           s.log("stubborn").find("ready") != std::string::npos &&
           s.log("far").find("ready") != std::string::npos;
  })) << p.err();
  // The remote node was given the common arguments through the (stand-in) ssh.
  EXPECT_NE(s.log("far").find("[--deployment] [" + s.deployment.string() + "] [--name] [far]"),
            std::string::npos)
      << s.log("far");
  const auto pids =
      std::vector<int>{child_pids(s.log("polite")).at(0), child_pids(s.log("stubborn")).at(0),
                       child_pids(s.log("far")).at(0)};
  p.signal(SIGINT);
  ASSERT_EQ(p.wait(kTimeout), 0) << p.err();
  for (const int pid : pids) EXPECT_TRUE(not_running(pid)) << pid;
  const auto launch_log = read_file(s.run_dir / "launch.log");
  EXPECT_NE(launch_log.find("polite: stopped (exit 0"), std::string::npos) << launch_log;
  EXPECT_NE(launch_log.find("stubborn: still running, SIGKILL"), std::string::npos) << launch_log;
  EXPECT_NE(launch_log.find("stubborn: stopped (signal 9"), std::string::npos) << launch_log;
  // The remote node stopped on end of input (the ssh channel), exit 0 passed back.
  EXPECT_NE(s.log("far").find("got SIGTERM, exit 0"), std::string::npos) << s.log("far");
  EXPECT_NE(launch_log.find("far: stopped (exit 0"), std::string::npos) << launch_log;
  EXPECT_NE(launch_log.find("status: "), std::string::npos) << launch_log;
  EXPECT_TRUE(fs::exists(s.run_dir / "plan.txt"));
}

TEST(SigLaunch, CrashingNodeIsRestartedCountedAndReportedAsAFailure) {
  LaunchFixture s;
  const auto file =
      s.launch(s.node("polite", "") + s.node("crasher", "--exit-after-ms, 0, --exit-code, 3"));
  ChildProcess p("sig-launch", {"--launch", file.string(), "up", "--run-dir", s.run_dir.string()},
                 s.dir.path(), "up");
  ASSERT_TRUE(await([&] {
    return read_file(s.run_dir / "launch.log").find("gave up after 2 restarts") !=
           std::string::npos;
  })) << p.err();
  // Three runs (the first and max_restarts = 2 restarts), each in the node's log.
  EXPECT_EQ(child_pids(s.log("crasher")).size(), 3u) << s.log("crasher");
  EXPECT_EQ(child_pids(s.log("polite")).size(), 1u);
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait(kTimeout), 1) << p.err();  // a node failed for good
  const auto launch_log = read_file(s.run_dir / "launch.log");
  EXPECT_NE(launch_log.find("crasher: gave-up (exit 3, restarts 2)"), std::string::npos)
      << launch_log;
  EXPECT_NE(launch_log.find("status: polite=running"), std::string::npos) << launch_log;
}

TEST(SigLaunch, BadLaunchFileExitsTwoWithFileAndLine) {
  LaunchFixture s;
  const auto file = s.launch("  polite: {args: [--x]}\n  nobody: {}\n");  // line 8
  ChildProcess p("sig-launch", {"--launch", file.string(), "up"}, s.dir.path(), "bad");
  ASSERT_EQ(p.wait(kTimeout), 2);
  EXPECT_NE(p.err().find(file.string() + ":8:"), std::string::npos) << p.err();
}

TEST(SigLaunch, MissingProgramOrUnknownNodeIsRefusedBeforeStartingAnything) {
  LaunchFixture s;
  const auto file = s.launch(s.node("polite", "") + "  stubborn: {executable: /nonexistent/x}\n");
  {
    ChildProcess p("sig-launch", {"--launch", file.string(), "up", "--run-dir", s.run_dir.string()},
                   s.dir.path(), "missing");
    ASSERT_EQ(p.wait(kTimeout), 1);
    EXPECT_NE(p.err().find("/nonexistent/x"), std::string::npos) << p.err();
    EXPECT_FALSE(fs::exists(s.run_dir / "polite.log"));
  }
  {
    ChildProcess p("sig-launch", {"--launch", file.string(), "up", "--only", "polite,sound"},
                   s.dir.path(), "only");
    ASSERT_EQ(p.wait(kTimeout), 1);
    EXPECT_NE(p.err().find("'sound' is not a node"), std::string::npos) << p.err();
  }
}

}  // namespace

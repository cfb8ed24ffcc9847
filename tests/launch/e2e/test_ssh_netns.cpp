// sig-launch over real ssh: two "hosts" (network namespaces, each running its own sshd) and the
// launcher in a third, joined by veth pairs. The launcher starts one node on each host over ssh
// and one locally; the test checks that each node runs in the namespace the deployment names,
// that a node killed on its host is restarted through ssh, and that Ctrl-C stops them all.
// Needs root, iproute2 and openssh-server (sshd); skipped otherwise. Label: e2e.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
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
constexpr auto kTimeout = milliseconds(30'000);

bool await(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return condition();
}

int sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

std::vector<int> ready_pids(const std::string& log) {
  std::vector<int> pids;
  const std::regex re("test-child pid=([0-9]+) ready");
  for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it) {
    pids.push_back(std::stoi((*it)[1]));
  }
  return pids;
}

// The network namespace a process is in, as an inode number (0 if it is gone).
ino_t net_ns_of_pid(int pid) {
  struct stat st {};
  if (::stat(("/proc/" + std::to_string(pid) + "/ns/net").c_str(), &st) != 0) return 0;
  return st.st_ino;
}
ino_t net_ns_named(const std::string& name) {
  struct stat st {};
  if (::stat(("/run/netns/" + name).c_str(), &st) != 0) return 0;
  return st.st_ino;
}

bool running(int pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return false;
  const auto close = stat.rfind(')');
  return close == std::string::npos || close + 2 >= stat.size() || stat[close + 2] != 'Z';
}

// Namespaces: <tag>l (launcher), <tag>a and <tag>b (two hosts); 10.231.{1,2}.{1,2}/30.
class SshNetns : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root (ip netns)";
    if (!fs::exists("/usr/sbin/sshd")) GTEST_SKIP() << "needs sshd (Debian package openssh-server)";
    if (!fs::exists("/usr/bin/ssh-keygen") || !fs::exists("/usr/sbin/ip")) {
      GTEST_SKIP() << "needs ssh-keygen and ip";
    }
    tag_ = "sl" + std::to_string(::getpid() % 100000);
    if (sh("ip netns add " + ns("l")) != 0) GTEST_SKIP() << "cannot create network namespaces";
    created_ = true;
    for (const std::string host : {"a", "b"}) {
      const std::string k = host == "a" ? "1" : "2";
      ASSERT_EQ(sh("ip netns add " + ns(host)), 0);
      ASSERT_EQ(sh("ip link add " + tag_ + "l" + host + " netns " + ns("l") +
                   " type veth peer name " + tag_ + host + " netns " + ns(host)),
                0);
      ASSERT_EQ(sh("ip -n " + ns("l") + " addr add 10.231." + k + ".1/30 dev " + tag_ + "l" + host),
                0);
      ASSERT_EQ(sh("ip -n " + ns(host) + " addr add 10.231." + k + ".2/30 dev " + tag_ + host), 0);
      ASSERT_EQ(sh("ip -n " + ns("l") + " link set " + tag_ + "l" + host + " up"), 0);
      ASSERT_EQ(sh("ip -n " + ns(host) + " link set " + tag_ + host + " up"), 0);
      ASSERT_EQ(sh("ip -n " + ns(host) + " link set lo up"), 0);
    }
    ASSERT_EQ(sh("ip -n " + ns("l") + " link set lo up"), 0);

    // Keys: one host key, one client key authorised for root.
    ASSERT_EQ(sh("ssh-keygen -q -t ed25519 -N '' -f " + (dir_ / "host_key").string()), 0);
    ASSERT_EQ(sh("ssh-keygen -q -t ed25519 -N '' -f " + (dir_ / "client_key").string()), 0);
    fs::copy_file(dir_ / "client_key.pub", dir_ / "authorized_keys");
    fs::create_directories("/run/sshd");  // sshd's privilege separation directory
    for (const std::string host : {"a", "b"}) {
      const std::string k = host == "a" ? "1" : "2";
      const auto cfg =
          dir_.write("sshd-" + host + ".conf", "ListenAddress 10.231." + k +
                                                   ".2\n"
                                                   "Port 22\n"
                                                   "HostKey " +
                                                   (dir_ / "host_key").string() +
                                                   "\n"
                                                   "PidFile " +
                                                   (dir_ / ("sshd-" + host + ".pid")).string() +
                                                   "\n"
                                                   "AuthorizedKeysFile " +
                                                   (dir_ / "authorized_keys").string() +
                                                   "\n"
                                                   "StrictModes no\n"
                                                   "PermitRootLogin prohibit-password\n"
                                                   "PasswordAuthentication no\n"
                                                   "KbdInteractiveAuthentication no\n"
                                                   "UsePAM no\n"
                                                   "LogLevel VERBOSE\n");
      sshd_.push_back(std::make_unique<ChildProcess>(
          "/usr/sbin/ip",
          std::vector<std::string>{"netns", "exec", ns(host), "/usr/sbin/sshd", "-D", "-e", "-f",
                                   cfg.string()},
          dir_.path(), "sshd-" + host));
      ASSERT_TRUE(sshd_.back()->wait_for_log("Server listening on", kTimeout))
          << sshd_.back()->err();
    }
  }

  void TearDown() override {
    sshd_.clear();  // SIGKILL and reap
    if (created_) {
      for (const std::string host : {"l", "a", "b"}) sh("ip netns del " + ns(host));
    }
  }

  std::string ns(const std::string& host) const { return tag_ + host; }

  std::string ssh_host(const std::string& address) const {
    return "  - address: " + address + "\n    ssh: root@" + address + "\n    ssh_options: [-i, " +
           (dir_ / "client_key").string() +
           ", -o, BatchMode=yes, -o, StrictHostKeyChecking=no, -o, UserKnownHostsFile=/dev/null,"
           " -o, LogLevel=ERROR, -o, ConnectTimeout=5]\n";
  }

  TempDir dir_{"ssh-netns"};
  std::string tag_;
  bool created_ = false;
  std::vector<std::unique_ptr<ChildProcess>> sshd_;
};

TEST_F(SshNetns, NodesRunOnTheirHostsRestartAfterAKillAndStopOnCtrlC) {
  dir_.write("deployment.yaml",
             "auth: {key_env: SIGTRACK_KEY}\n"
             "time_master: association\n"
             "nodes:\n"
             "  sound:       {host: 10.231.1.2, port: 7101}\n"
             "  face:        {host: 10.231.2.2, port: 7102}\n"
             "  association: {host: 127.0.0.1, port: 7105, subscribes: [sound, face]}\n");
  const auto launch =
      dir_.write("launch.yaml",
                 "deployment: deployment.yaml\n"
                 "supervisor: {restart_initial_ms: 100, restart_max_ms: 400, max_restarts: 3,\n"
                 "             stop_timeout_ms: 2000, status_interval_ms: 1000}\n"
                 "hosts:\n" +
                     ssh_host("10.231.1.2") + ssh_host("10.231.2.2") +
                     "nodes:\n"
                     "  sound:       {executable: " +
                     kChild +
                     "}\n"
                     "  face:        {executable: " +
                     kChild +
                     "}\n"
                     "  association: {executable: " +
                     kChild + "}\n");
  const auto run_dir = dir_ / "run";
  auto log = [&](const std::string& node) { return read_file(run_dir / (node + ".log")); };
  ChildProcess launcher(
      "/usr/sbin/ip",
      {"netns", "exec", ns("l"), (sigtrack::testing::bin_dir() / "sig-launch").string(), "--launch",
       launch.string(), "up", "--run-dir", run_dir.string()},
      dir_.path(), "launcher");
  ASSERT_TRUE(await([&] {
    return ready_pids(log("sound")).size() == 1 && ready_pids(log("face")).size() == 1 &&
           ready_pids(log("association")).size() == 1;
  })) << launcher.err()
      << log("sound") << log("face");

  // Each node in the namespace of the host the deployment names.
  const int sound_pid = ready_pids(log("sound"))[0];
  EXPECT_EQ(net_ns_of_pid(sound_pid), net_ns_named(ns("a")));
  EXPECT_EQ(net_ns_of_pid(ready_pids(log("face"))[0]), net_ns_named(ns("b")));
  EXPECT_EQ(net_ns_of_pid(ready_pids(log("association"))[0]), net_ns_named(ns("l")));
  // The node got the common arguments through ssh and the remote shell.
  EXPECT_NE(log("sound").find("[--name] [sound]"), std::string::npos) << log("sound");

  // Killed on its host: ssh passes the status back (137), the launcher restarts it over ssh.
  ASSERT_EQ(::kill(sound_pid, SIGKILL), 0);
  ASSERT_TRUE(await([&] { return ready_pids(log("sound")).size() == 2; }))
      << log("sound") << read_file(run_dir / "launch.log");
  EXPECT_NE(log("sound").find("ended: exit 137"), std::string::npos) << log("sound");
  const int restarted_pid = ready_pids(log("sound"))[1];
  EXPECT_NE(restarted_pid, sound_pid);
  EXPECT_EQ(net_ns_of_pid(restarted_pid), net_ns_named(ns("a")));

  const std::vector<int> pids{restarted_pid, ready_pids(log("face"))[0],
                              ready_pids(log("association"))[0]};
  launcher.signal(SIGINT);
  ASSERT_EQ(launcher.wait(kTimeout), 0) << launcher.err();
  // The remote nodes stopped on the end of their ssh channel's input: SIGTERM, exit 0.
  for (const std::string node : {"sound", "face", "association"}) {
    EXPECT_NE(log(node).find("got SIGTERM, exit 0"), std::string::npos) << node << ":\n"
                                                                        << log(node);
  }
  for (const int pid : pids) EXPECT_TRUE(await([&] { return !running(pid); })) << pid;
}

}  // namespace

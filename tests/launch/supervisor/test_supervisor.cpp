// The local supervisor against a stand-in node (launch_test_child): restarts with back-off and
// their counts, giving up, clean stop with SIGTERM then SIGKILL, every child reaped.
#include <gtest/gtest.h>
#include <signal.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <functional>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "sigtrack/launch/supervisor.hpp"
#include "temp_dir.hpp"

namespace {

using namespace sigtrack;
using launch::ChildState;
using sigtrack::testing::TempDir;
using std::chrono::milliseconds;

const std::string kChild = LAUNCH_TEST_CHILD;

// Generous: the machine is shared by several builds; conditions are awaited, not slept for.
constexpr auto kAwait = std::chrono::seconds(20);

bool await(const std::function<bool()>& condition) {
  const auto deadline = std::chrono::steady_clock::now() + kAwait;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return condition();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

struct Harness {
  TempDir dir{"supervisor"};
  std::ostringstream log_text;
  std::shared_ptr<spdlog::logger> logger;
  std::unique_ptr<launch::Supervisor> sup;
  std::thread thread;
  launch::SupervisorResult result;
  std::atomic<bool> done{false};

  Harness(launch::SupervisorSettings s, std::vector<launch::ProcessSpec> specs) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text);
    logger = std::make_shared<spdlog::logger>("launch-test", sink);
    s.status_interval_ms = 0;
    sup = std::make_unique<launch::Supervisor>(s, std::move(specs), dir.path(), logger);
    thread = std::thread([this] {
      result = sup->run();
      done = true;
    });
  }
  ~Harness() {
    if (thread.joinable()) {
      sup->request_stop();
      thread.join();
    }
  }
  launch::ChildStatus child(std::size_t i) const { return sup->status().at(i); }
  std::string node_log(const std::string& name) const {
    return sigtrack::testing::read_file(sup->log_path(name));
  }
  // Stops (if asked) and waits for run() to return.
  bool finish(bool request_stop) {
    if (request_stop) sup->request_stop();
    if (!await([&] { return done.load(); })) return false;
    thread.join();
    return true;
  }
};

launch::ProcessSpec child_spec(const std::string& name, std::vector<std::string> args) {
  launch::ProcessSpec s;
  s.name = name;
  s.argv = {kChild};
  s.argv.insert(s.argv.end(), args.begin(), args.end());
  return s;
}

bool reaped(int pid) {
  int st = 0;
  return ::waitpid(pid, &st, WNOHANG) == -1 && errno == ECHILD && ::kill(pid, 0) == -1;
}

TEST(RestartDelay, DoublesFromTheInitialWaitUpToTheMaximum) {
  launch::SupervisorSettings s;
  s.restart_initial_ms = 500;
  s.restart_factor = 2.0;
  s.restart_max_ms = 30'000;
  // 500 * 2^(n-1): 500, 1000, 2000, 4000, ... 16000, then capped at 30000.
  EXPECT_EQ(launch::restart_delay_ms(s, 1), 500u);
  EXPECT_EQ(launch::restart_delay_ms(s, 2), 1000u);
  EXPECT_EQ(launch::restart_delay_ms(s, 3), 2000u);
  EXPECT_EQ(launch::restart_delay_ms(s, 6), 16000u);
  EXPECT_EQ(launch::restart_delay_ms(s, 7), 30000u);
  EXPECT_EQ(launch::restart_delay_ms(s, 40), 30000u);
  s.restart_factor = 1.5;
  EXPECT_EQ(launch::restart_delay_ms(s, 3), 1125u);  // 500 * 1.5^2
}

TEST(Supervisor, CrashingNodeIsRestartedWithBackoffThenGivenUp) {
  launch::SupervisorSettings s;
  s.restart_initial_ms = 40;
  s.restart_factor = 2.0;
  s.restart_max_ms = 100;
  s.max_restarts = 3;
  s.stable_after_ms = 60'000;
  Harness h(s, {child_spec("crasher", {"--exit-after-ms", "0", "--exit-code", "3"}),
                child_spec("steady", {})});
  ASSERT_TRUE(await([&] { return h.child(0).state == ChildState::kGaveUp; })) << h.log_text.str();
  const auto c = h.child(0);
  EXPECT_EQ(c.starts, 4u);  // the first run and max_restarts restarts
  EXPECT_EQ(c.restarts, 3u);
  ASSERT_TRUE(c.last_exit.has_value());
  EXPECT_FALSE(c.last_exit->signaled);
  EXPECT_EQ(c.last_exit->code, 3);
  // Each wait between an exit and the next start is at least the back-off: 40, 80, 100 (capped).
  ASSERT_EQ(c.runs.size(), 4u);
  const std::uint32_t expected_ms[] = {40, 80, 100};
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(c.runs[i].ended.has_value());
    const auto gap = c.runs[i + 1].started - *c.runs[i].ended;
    EXPECT_GE(gap, milliseconds(expected_ms[i])) << "restart " << i + 1;
  }
  // The node's log has the output of every run and the supervisor's marker lines.
  const auto log = h.node_log("crasher");
  EXPECT_EQ(count(log, "test-child pid="), 8u) << log;  // "ready" and "exit" per run
  EXPECT_EQ(count(log, "ended: exit 3"), 4u) << log;
  EXPECT_NE(log.find("gave up after 3 restarts"), std::string::npos) << log;
  // The other node is untouched by its neighbour's crashes.
  EXPECT_EQ(h.child(1).state, ChildState::kRunning);
  EXPECT_EQ(h.child(1).starts, 1u);
  ASSERT_TRUE(h.finish(true));
  EXPECT_TRUE(h.result.stop_requested);
  EXPECT_TRUE(h.result.any_gave_up());
}

TEST(Supervisor, KilledBySignalCountsAsACrash) {
  launch::SupervisorSettings s;
  s.restart_initial_ms = 10;
  s.restart_max_ms = 10;
  s.max_restarts = 1;
  Harness h(s, {child_spec("segv", {"--exit-after-ms", "0", "--raise", "11"})});
  ASSERT_TRUE(await([&] { return h.child(0).state == ChildState::kGaveUp; }));
  EXPECT_EQ(h.child(0).restarts, 1u);
  ASSERT_TRUE(h.child(0).last_exit.has_value());
  EXPECT_TRUE(h.child(0).last_exit->signaled);
  EXPECT_EQ(h.child(0).last_exit->code, SIGSEGV);
  // Nothing left to supervise: run() returns on its own.
  ASSERT_TRUE(h.finish(false));
  EXPECT_FALSE(h.result.stop_requested);
}

TEST(Supervisor, StableRunResetsTheBackoff) {
  launch::SupervisorSettings s;
  s.restart_initial_ms = 10;
  s.restart_factor = 10.0;
  s.restart_max_ms = 10'000;
  s.max_restarts = 2;
  s.stable_after_ms = 30;  // each run of 60 ms counts as healthy
  Harness h(s, {child_spec("flaky", {"--exit-after-ms", "60", "--exit-code", "1"})});
  // More restarts than max_restarts: the count restarts after every stable run.
  ASSERT_TRUE(await([&] { return h.child(0).restarts >= 4; })) << h.log_text.str();
  EXPECT_NE(h.child(0).state, ChildState::kGaveUp);
  EXPECT_LE(h.child(0).consecutive_failures, 1u);
  ASSERT_TRUE(h.finish(true));
}

TEST(Supervisor, ConfigurationErrorIsNotRestarted) {
  launch::SupervisorSettings s;
  s.restart_initial_ms = 10;
  Harness h(s, {child_spec("misconfigured", {"--exit-after-ms", "0", "--exit-code", "2"})});
  ASSERT_TRUE(await([&] { return h.child(0).state == ChildState::kGaveUp; }));
  EXPECT_EQ(h.child(0).starts, 1u);
  EXPECT_NE(h.child(0).last_error.find("no_restart_exit_codes"), std::string::npos);
  ASSERT_TRUE(h.finish(false));
}

TEST(Supervisor, CleanExitIsNotRestartedOnFailureMode) {
  launch::SupervisorSettings s;
  s.restart_initial_ms = 10;
  Harness h(s, {child_spec("oneshot", {"--exit-after-ms", "0", "--exit-code", "0"})});
  ASSERT_TRUE(h.finish(false));
  EXPECT_EQ(h.result.children.at(0).state, ChildState::kExited);
  EXPECT_EQ(h.result.children.at(0).starts, 1u);
  EXPECT_FALSE(h.result.any_gave_up());
}

TEST(Supervisor, MissingProgramIsGivenUpWithTheReason) {
  launch::SupervisorSettings s;
  launch::ProcessSpec spec;
  spec.name = "ghost";
  spec.argv = {"/nonexistent/sig-ghost"};
  Harness h(s, {spec});
  ASSERT_TRUE(h.finish(false));
  const auto& c = h.result.children.at(0);
  EXPECT_EQ(c.state, ChildState::kGaveUp);
  EXPECT_EQ(c.starts, 0u);
  EXPECT_NE(c.last_error.find("/nonexistent/sig-ghost"), std::string::npos) << c.last_error;
}

TEST(Supervisor, StopSendsSigtermThenSigkillAndReapsEveryChild) {
  launch::SupervisorSettings s;
  s.stop_timeout_ms = 300;
  Harness h(s, {child_spec("polite", {"--term-exit-code", "0"}),
                child_spec("stubborn", {"--ignore-term"}),
                child_spec("env", {"--exit-after-ms", "0", "--exit-code", "5"})});
  // The children are ready (their SIGTERM handlers installed) once they say so in their logs.
  ASSERT_TRUE(await([&] {
    return h.node_log("polite").find("ready") != std::string::npos &&
           h.node_log("stubborn").find("ready") != std::string::npos;
  }));
  const int polite_pid = h.child(0).pid;
  const int stubborn_pid = h.child(1).pid;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(h.finish(true));
  const auto took = std::chrono::steady_clock::now() - t0;
  const auto& polite = h.result.children.at(0);
  const auto& stubborn = h.result.children.at(1);
  EXPECT_EQ(polite.state, ChildState::kStopped);
  ASSERT_TRUE(polite.last_exit.has_value());
  EXPECT_TRUE(polite.last_exit->success()) << polite.last_exit->describe();
  EXPECT_NE(h.node_log("polite").find("got SIGTERM"), std::string::npos);
  EXPECT_EQ(stubborn.state, ChildState::kStopped);
  ASSERT_TRUE(stubborn.last_exit.has_value());
  EXPECT_TRUE(stubborn.last_exit->signaled);
  EXPECT_EQ(stubborn.last_exit->code, SIGKILL);
  // SIGKILL comes only after the stop timeout.
  EXPECT_GE(took, milliseconds(s.stop_timeout_ms));
  // A child in back-off is not restarted after the stop.
  EXPECT_NE(h.result.children.at(2).state, ChildState::kRunning);
  // Reaped: not our children any more (no zombie), and gone.
  EXPECT_TRUE(reaped(polite_pid));
  EXPECT_TRUE(reaped(stubborn_pid));
}

TEST(Supervisor, SecondStopRequestKillsAtOnce) {
  launch::SupervisorSettings s;
  s.stop_timeout_ms = 60'000;  // would make the test time out if the second request were ignored
  Harness h(s, {child_spec("stubborn", {"--ignore-term"})});
  ASSERT_TRUE(await([&] { return h.node_log("stubborn").find("ready") != std::string::npos; }));
  h.sup->request_stop();
  ASSERT_TRUE(await([&] { return h.child(0).state == ChildState::kStopping; }));
  h.sup->request_stop();
  ASSERT_TRUE(h.finish(false));
  ASSERT_TRUE(h.result.children.at(0).last_exit.has_value());
  EXPECT_EQ(h.result.children.at(0).last_exit->code, SIGKILL);
}

TEST(Supervisor, EnvironmentIsPassedToTheChild) {
  launch::SupervisorSettings s;
  launch::ProcessSpec spec;
  spec.name = "env";
  spec.argv = {"/bin/sh", "-c", "echo \"config=$SIGTRACK_CONFIG_DIR\""};
  spec.env = {{"SIGTRACK_CONFIG_DIR", "/opt/sig/config"}};
  Harness h(s, {spec});
  ASSERT_TRUE(h.finish(false));
  EXPECT_NE(h.node_log("env").find("config=/opt/sig/config\n"), std::string::npos)
      << h.node_log("env");
}

}  // namespace

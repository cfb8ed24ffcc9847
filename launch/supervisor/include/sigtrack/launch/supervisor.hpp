#pragma once
// The local supervisor: starts each process (a node, or the ssh client of a remote node), gathers
// its stdout and stderr into <log dir>/<name>.log (appended across restarts, with a marker line
// per start and exit), restarts a process that exits with exponential back-off up to a limit,
// and on request stops them all: SIGTERM (or closing stdin, for a remote node), then SIGKILL
// after the stop timeout. Every child is reaped: none is left a zombie.
//
// Each child runs in its own process group, so a Ctrl-C at the terminal reaches only the
// launcher (which then stops the nodes in order) and a signal to a node reaches all of its
// processes. Children are watched through pidfds (Linux >= 5.3): the loop sleeps in poll()
// until a child exits, a restart is due, a status line is due or a stop is requested.
//
//   Supervisor sup(settings, specs, run_dir, logger);
//   std::thread t([&] { result = sup.run(); });   // or run() on the main thread
//   ... sup.request_stop();                       // async-signal-safe (from a SIGINT handler)

#include <spdlog/logger.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/launch/launch_types.hpp"

namespace sigtrack::launch {

// How a process ended.
struct ExitInfo {
  bool signaled = false;
  int code = 0;  // exit status, or the signal number when signaled
  bool success() const { return !signaled && code == 0; }
  // "exit 3", "signal 9 (Killed)"
  std::string describe() const;
  // The shell's convention: the status, or 128 + signal.
  int shell_status() const { return signaled ? 128 + code : code; }
};

enum class ChildState {
  kPending,  // not started yet
  kRunning,
  kBackoff,   // exited, restart scheduled
  kStopping,  // stop requested, waiting for it to exit
  kStopped,   // exited after a stop request
  kExited,    // exited and not restarted (clean exit, or restart: never)
  kGaveUp,    // failed and will not be restarted (limit reached, or a no-restart status)
};
const char* to_string(ChildState state);

struct RunRecord {
  std::chrono::steady_clock::time_point started;
  std::optional<std::chrono::steady_clock::time_point> ended;
  std::optional<ExitInfo> exit;
};

struct ChildStatus {
  std::string name;
  ChildState state = ChildState::kPending;
  int pid = 0;                             // of the current or last run (0: never started)
  std::uint32_t starts = 0;                // successful spawns
  std::uint32_t restarts = 0;              // spawns after the first
  std::uint32_t consecutive_failures = 0;  // since the last stable run
  std::optional<ExitInfo> last_exit;
  std::string last_error;       // why it could not be started or was given up
  std::vector<RunRecord> runs;  // the most recent runs, oldest first (bounded)
};

struct SupervisorResult {
  bool stop_requested = false;
  std::vector<ChildStatus> children;
  bool any_gave_up() const;
};

class Supervisor {
 public:
  // The runs kept per child in ChildStatus::runs.
  static constexpr std::size_t kRunHistory = 64;

  Supervisor(SupervisorSettings settings, std::vector<ProcessSpec> specs,
             std::filesystem::path log_dir, std::shared_ptr<spdlog::logger> logger);
  ~Supervisor();  // kills and reaps whatever is still running (run() normally has)
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts every process and supervises them until request_stop() or until none is running or
  // waiting to restart; then stops all and returns their final state. Call once.
  SupervisorResult run();

  // Async-signal-safe. A second request while stopping skips the wait: SIGKILL at once.
  void request_stop() noexcept;

  // A snapshot, safe from any thread.
  std::vector<ChildStatus> status() const;

  std::filesystem::path log_path(const std::string& name) const;

 private:
  struct Child;
  void start(Child& c);
  void on_exit(Child& c, const ExitInfo& exit);
  bool reap(Child& c);
  void stop_all();
  void log_status();
  void mark(const Child& c, const std::string& line) const;

  SupervisorSettings settings_;
  std::filesystem::path log_dir_;
  std::shared_ptr<spdlog::logger> logger_;
  std::vector<std::unique_ptr<Child>> children_;
  int wake_fd_ = -1;  // eventfd written by request_stop()
  std::atomic<int> stop_requests_{0};
  mutable std::mutex mutex_;  // guards the ChildStatus of every child
};

}  // namespace sigtrack::launch

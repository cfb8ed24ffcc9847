#pragma once
// What the launcher's parts hand each other: how the supervisor restarts and stops the node
// processes, and one process to supervise. The defaults are the values shipped in
// deploy/launch-local.yaml (`supervisor:`); a launch file may leave any of them out.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sigtrack::launch {

enum class RestartMode {
  kNever,      // a node that exits stays down
  kOnFailure,  // restart after a non-zero exit or a signal (not after a clean exit 0)
  kAlways,     // restart after any exit, even 0
};

struct SupervisorSettings {
  RestartMode restart = RestartMode::kOnFailure;
  // Exponential back-off: the n-th consecutive restart waits
  // min(restart_initial_ms * restart_factor^(n-1), restart_max_ms).
  std::uint32_t restart_initial_ms = 500;
  double restart_factor = 2.0;
  std::uint32_t restart_max_ms = 30'000;
  // Consecutive restarts before the supervisor gives up on a node (0: never restart).
  std::uint32_t max_restarts = 10;
  // A run this long counts as healthy: the consecutive count (and so the back-off) starts again.
  std::uint32_t stable_after_ms = 60'000;
  // On stop: SIGTERM (or end of input for a remote node), then SIGKILL after this long.
  std::uint32_t stop_timeout_ms = 5'000;
  // Period of the status line in the log (0: only on changes).
  std::uint32_t status_interval_ms = 10'000;
  // Exit statuses a restart cannot cure: run_node_main exits 2 on a configuration error.
  std::vector<int> no_restart_exit_codes = {2};
};

// The wait before the `consecutive`-th restart in a row (1-based).
inline std::uint32_t restart_delay_ms(const SupervisorSettings& s, std::uint32_t consecutive) {
  if (consecutive == 0) return 0;
  const double delay =
      static_cast<double>(s.restart_initial_ms) * std::pow(s.restart_factor, consecutive - 1.0);
  return static_cast<std::uint32_t>(std::min(delay, static_cast<double>(s.restart_max_ms)));
}

// One supervised process: a node, or the ssh client running a node on another host.
struct ProcessSpec {
  std::string name;               // the node's name; its log is <run dir>/<name>.log
  std::vector<std::string> argv;  // argv[0] is a path or a name looked up in $PATH
  std::vector<std::pair<std::string, std::string>> env;  // added to the launcher's environment
  // The child's stdin is a pipe the supervisor holds; stopping closes it first (the remote
  // wrapper stops its node on end of input), SIGTERM follows only after stop_timeout_ms.
  // Otherwise stdin is /dev/null and stopping starts with SIGTERM.
  bool stop_by_closing_stdin = false;
};

}  // namespace sigtrack::launch

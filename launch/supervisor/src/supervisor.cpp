// The local supervisor: spawn, watch (pidfd + poll), restart with back-off, stop, reap.

#include "sigtrack/launch/supervisor.hpp"

#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/eventfd.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

extern char** environ;

namespace sigtrack::launch {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Used when pidfds are unavailable (kernel < 5.3): how often exits are looked for.
constexpr int kFallbackPollMs = 20;

int open_pidfd(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
#else
  (void)pid;
  return -1;
#endif
}

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03d}Z",
                     fmt::gmtime(std::chrono::system_clock::to_time_t(now)), ms);
}

std::string join_argv(const std::vector<std::string>& argv) {
  return fmt::format("{}", fmt::join(argv, " "));
}

int ms_until(Clock::time_point t, Clock::time_point now) {
  if (t <= now) return 0;
  // Round up so that the wake-up is not a hair early (which would spin once).
  return static_cast<int>(std::chrono::ceil<milliseconds>(t - now).count());
}

// The environment of a child: ours, with the spec's variables replaced or added.
std::vector<std::string> child_environment(
    const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string_view entry(*e);
    const auto eq = entry.find('=');
    const auto key = entry.substr(0, eq);
    const bool replaced =
        std::any_of(extra.begin(), extra.end(), [&](const auto& kv) { return kv.first == key; });
    if (!replaced) env.emplace_back(entry);
  }
  for (const auto& [k, v] : extra) env.push_back(k + "=" + v);
  return env;
}

}  // namespace

std::string ExitInfo::describe() const {
  if (!signaled) return fmt::format("exit {}", code);
  const char* name = ::strsignal(code);
  return fmt::format("signal {} ({})", code, name != nullptr ? name : "?");
}

const char* to_string(ChildState state) {
  switch (state) {
    case ChildState::kPending:
      return "pending";
    case ChildState::kRunning:
      return "running";
    case ChildState::kBackoff:
      return "backoff";
    case ChildState::kStopping:
      return "stopping";
    case ChildState::kStopped:
      return "stopped";
    case ChildState::kExited:
      return "exited";
    case ChildState::kGaveUp:
      return "gave-up";
  }
  return "?";
}

bool SupervisorResult::any_gave_up() const {
  return std::any_of(children.begin(), children.end(),
                     [](const ChildStatus& c) { return c.state == ChildState::kGaveUp; });
}

struct Supervisor::Child {
  ProcessSpec spec;
  ChildStatus status;
  int pidfd = -1;
  int stdin_fd = -1;  // our end of the child's stdin pipe (stop_by_closing_stdin)
  Clock::time_point next_start{};
  bool term_sent = false;
  bool kill_sent = false;
};

Supervisor::Supervisor(SupervisorSettings settings, std::vector<ProcessSpec> specs,
                       std::filesystem::path log_dir, std::shared_ptr<spdlog::logger> logger)
    : settings_(std::move(settings)), log_dir_(std::move(log_dir)), logger_(std::move(logger)) {
  for (auto& s : specs) {
    if (s.name.empty() || s.name.find('/') != std::string::npos) {
      throw std::invalid_argument(fmt::format("process name '{}' cannot name a log file", s.name));
    }
    if (s.argv.empty()) throw std::invalid_argument("process '" + s.name + "' has no argv");
    auto c = std::make_unique<Child>();
    c->status.name = s.name;
    c->spec = std::move(s);
    children_.push_back(std::move(c));
  }
  std::filesystem::create_directories(log_dir_);
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) throw std::runtime_error(fmt::format("eventfd: {}", std::strerror(errno)));
}

Supervisor::~Supervisor() {
  for (auto& c : children_) {
    if (c->status.state == ChildState::kRunning || c->status.state == ChildState::kStopping) {
      ::kill(-c->status.pid, SIGKILL);
      int st = 0;
      ::waitpid(c->status.pid, &st, 0);
    }
    if (c->pidfd >= 0) ::close(c->pidfd);
    if (c->stdin_fd >= 0) ::close(c->stdin_fd);
  }
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

std::filesystem::path Supervisor::log_path(const std::string& name) const {
  return log_dir_ / (name + ".log");
}

void Supervisor::request_stop() noexcept {
  stop_requests_.fetch_add(1);
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = ::write(wake_fd_, &one, sizeof one);
}

std::vector<ChildStatus> Supervisor::status() const {
  std::lock_guard lock(mutex_);
  std::vector<ChildStatus> out;
  for (const auto& c : children_) out.push_back(c->status);
  return out;
}

void Supervisor::mark(const Child& c, const std::string& line) const {
  const std::string text = fmt::format("[sig-launch {}] {}\n", utc_now(), line);
  const int fd =
      ::open(log_path(c.spec.name).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  [[maybe_unused]] const auto n = ::write(fd, text.data(), text.size());
  ::close(fd);
}

void Supervisor::start(Child& c) {
  const auto log = log_path(c.spec.name);
  const bool restart = c.status.starts > 0;
  mark(c, fmt::format("{} {} (start {}): {}", restart ? "restarting" : "starting", c.spec.name,
                      c.status.starts + 1, join_argv(c.spec.argv)));

  int stdin_pipe[2] = {-1, -1};
  if (c.spec.stop_by_closing_stdin && ::pipe2(stdin_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdin_pipe[0] >= 0) {
    posix_spawn_file_actions_adddup2(&fa, stdin_pipe[0], 0);
  } else {
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  }
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);

  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Own process group: Ctrl-C reaches only the launcher; kill(-pgid) reaches the whole node.
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGCHLD, SIGQUIT}) sigaddset(&defaults, s);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<std::string> argv_s = c.spec.argv;
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = child_environment(c.spec.env);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, argv[0], &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (stdin_pipe[0] >= 0) ::close(stdin_pipe[0]);

  std::lock_guard lock(mutex_);
  if (rc != 0) {
    if (stdin_pipe[1] >= 0) ::close(stdin_pipe[1]);
    // A program that is not there will not appear by waiting: no retry.
    c.status.state = ChildState::kGaveUp;
    c.status.last_error = fmt::format("cannot start {}: {}", argv_s[0], std::strerror(rc));
    mark(c, c.status.last_error);
    logger_->error("{}: {}", c.spec.name, c.status.last_error);
    return;
  }
  c.stdin_fd = stdin_pipe[1];
  c.pidfd = open_pidfd(pid);
  c.term_sent = c.kill_sent = false;
  c.status.pid = pid;
  c.status.state = ChildState::kRunning;
  if (restart) ++c.status.restarts;
  ++c.status.starts;
  c.status.runs.push_back({Clock::now(), std::nullopt, std::nullopt});
  if (c.status.runs.size() > kRunHistory) c.status.runs.erase(c.status.runs.begin());
  logger_->info("{}: {} (pid {}, start {}, restarts {})", c.spec.name,
                restart ? "restarted" : "started", pid, c.status.starts, c.status.restarts);
}

bool Supervisor::reap(Child& c) {
  int st = 0;
  const pid_t r = ::waitpid(c.status.pid, &st, WNOHANG);
  if (r != c.status.pid) return false;
  ExitInfo exit;
  exit.signaled = WIFSIGNALED(st);
  exit.code = exit.signaled ? WTERMSIG(st) : WEXITSTATUS(st);
  // Whatever the node left behind in its group (a shell's children) goes with it, so that a
  // restart finds its port free.
  ::kill(-c.status.pid, SIGKILL);
  if (c.pidfd >= 0) ::close(c.pidfd);
  c.pidfd = -1;
  if (c.stdin_fd >= 0) ::close(c.stdin_fd);
  c.stdin_fd = -1;
  on_exit(c, exit);
  return true;
}

void Supervisor::on_exit(Child& c, const ExitInfo& exit) {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  auto& st = c.status;
  st.last_exit = exit;
  if (!st.runs.empty()) {
    st.runs.back().ended = now;
    st.runs.back().exit = exit;
  }
  const auto ran = st.runs.empty() ? Clock::duration::zero() : now - st.runs.back().started;
  const double ran_s = std::chrono::duration<double>(ran).count();
  mark(c, fmt::format("{} (pid {}) ended: {} after {:.3f} s", c.spec.name, st.pid, exit.describe(),
                      ran_s));

  if (st.state == ChildState::kStopping) {
    st.state = ChildState::kStopped;
    logger_->info("{}: stopped ({})", c.spec.name, exit.describe());
    return;
  }
  if (ran >= milliseconds(settings_.stable_after_ms)) st.consecutive_failures = 0;
  const bool wants_restart = settings_.restart == RestartMode::kAlways ||
                             (settings_.restart == RestartMode::kOnFailure && !exit.success());
  if (!wants_restart) {
    st.state = ChildState::kExited;
    (exit.success() ? logger_->info("{}: exited ({}), not restarted", c.spec.name, exit.describe())
                    : logger_->warn("{}: exited ({}), not restarted (restart: never)", c.spec.name,
                                    exit.describe()));
    return;
  }
  const auto& no_restart = settings_.no_restart_exit_codes;
  if (!exit.signaled &&
      std::find(no_restart.begin(), no_restart.end(), exit.code) != no_restart.end()) {
    st.state = ChildState::kGaveUp;
    st.last_error = fmt::format(
        "{}: a restart cannot cure this status (no_restart_exit_codes; 2 is a configuration "
        "error, see the log)",
        exit.describe());
    logger_->error("{}: {}", c.spec.name, st.last_error);
    mark(c, "not restarted: " + st.last_error);
    return;
  }
  if (st.consecutive_failures >= settings_.max_restarts) {
    st.state = ChildState::kGaveUp;
    st.last_error = fmt::format("gave up after {} restarts in a row (max_restarts); last {}",
                                st.consecutive_failures, exit.describe());
    logger_->error("{}: {}", c.spec.name, st.last_error);
    mark(c, st.last_error);
    return;
  }
  ++st.consecutive_failures;
  const auto delay = restart_delay_ms(settings_, st.consecutive_failures);
  st.state = ChildState::kBackoff;
  c.next_start = now + milliseconds(delay);
  logger_->warn("{}: {}; restart {} in {} ms", c.spec.name, exit.describe(),
                st.consecutive_failures, delay);
}

void Supervisor::log_status() {
  std::vector<std::string> parts;
  {
    std::lock_guard lock(mutex_);
    for (const auto& c : children_) {
      const auto& s = c->status;
      std::string part = fmt::format("{}={}", s.name, to_string(s.state));
      if (s.state == ChildState::kRunning) part += fmt::format("(pid {})", s.pid);
      if (s.restarts > 0) part += fmt::format(" restarts={}", s.restarts);
      if (s.last_exit && s.state != ChildState::kRunning) {
        part += fmt::format(" last={}", s.last_exit->describe());
      }
      parts.push_back(std::move(part));
    }
  }
  logger_->info("status: {}", fmt::join(parts, ", "));
}

SupervisorResult Supervisor::run() {
  SupervisorResult result;
  for (auto& c : children_) {
    if (stop_requests_.load() > 0) break;
    start(*c);
  }
  log_status();
  auto next_status = Clock::now() + milliseconds(settings_.status_interval_ms);

  while (stop_requests_.load() == 0) {
    const auto now = Clock::now();
    // Restarts that are due.
    for (auto& c : children_) {
      if (c->status.state == ChildState::kBackoff && c->next_start <= now) start(*c);
    }
    std::vector<pollfd> fds{{wake_fd_, POLLIN, 0}};
    bool alive = false;
    bool blind = false;  // a running child without a pidfd: look every kFallbackPollMs
    int timeout = -1;
    for (auto& c : children_) {
      if (c->status.state == ChildState::kRunning) {
        alive = true;
        if (c->pidfd >= 0) {
          fds.push_back({c->pidfd, POLLIN, 0});
        } else {
          blind = true;
        }
      } else if (c->status.state == ChildState::kBackoff) {
        alive = true;
        const int t = ms_until(c->next_start, now);
        timeout = timeout < 0 ? t : std::min(timeout, t);
      }
    }
    if (!alive) {
      logger_->info("no node is running or waiting to restart");
      break;
    }
    if (settings_.status_interval_ms > 0) {
      const int t = ms_until(next_status, now);
      timeout = timeout < 0 ? t : std::min(timeout, t);
    }
    if (blind) timeout = timeout < 0 ? kFallbackPollMs : std::min(timeout, kFallbackPollMs);
    ::poll(fds.data(), fds.size(), timeout);
    std::uint64_t drained = 0;
    [[maybe_unused]] const auto n = ::read(wake_fd_, &drained, sizeof drained);
    for (auto& c : children_) {
      if (c->status.state == ChildState::kRunning) reap(*c);
    }
    if (settings_.status_interval_ms > 0 && Clock::now() >= next_status) {
      log_status();
      next_status = Clock::now() + milliseconds(settings_.status_interval_ms);
    }
  }
  result.stop_requested = stop_requests_.load() > 0;
  stop_all();
  log_status();
  result.children = status();
  return result;
}

void Supervisor::stop_all() {
  std::size_t stopping = 0;
  {
    std::lock_guard lock(mutex_);
    for (auto& c : children_) {
      auto& st = c->status.state;
      if (st == ChildState::kRunning) {
        st = ChildState::kStopping;
        ++stopping;
      } else if (st == ChildState::kBackoff || st == ChildState::kPending) {
        st = ChildState::kStopped;  // no restart after a stop
      }
    }
  }
  if (stopping == 0) return;
  logger_->info("stopping {} node(s): SIGTERM, SIGKILL after {} ms", stopping,
                settings_.stop_timeout_ms);
  // A remote node stops when its ssh channel's input ends; the ssh client itself gets SIGTERM
  // only after the timeout (the wrapper there escalates to SIGKILL on its own).
  for (auto& c : children_) {
    if (c->status.state != ChildState::kStopping) continue;
    if (c->spec.stop_by_closing_stdin && c->stdin_fd >= 0) {
      ::close(c->stdin_fd);
      c->stdin_fd = -1;
    } else {
      ::kill(-c->status.pid, SIGTERM);
      c->term_sent = true;
    }
  }
  const auto timeout = milliseconds(settings_.stop_timeout_ms);
  auto deadline = Clock::now() + timeout;
  int phase = 0;  // 0: waiting after the first signal; 1: after SIGTERM to ssh; 2: after SIGKILL
  const int requests_at_start = stop_requests_.load();
  for (;;) {
    std::vector<pollfd> fds{{wake_fd_, POLLIN, 0}};
    bool any = false;
    bool blind = false;
    for (auto& c : children_) {
      if (c->status.state != ChildState::kStopping) continue;
      any = true;
      if (c->pidfd >= 0) {
        fds.push_back({c->pidfd, POLLIN, 0});
      } else {
        blind = true;
      }
    }
    if (!any) break;
    const auto now = Clock::now();
    const bool forced = stop_requests_.load() > requests_at_start && phase < 2;
    if (now >= deadline || forced) {
      for (auto& c : children_) {
        if (c->status.state != ChildState::kStopping) continue;
        const bool kill_now = forced || phase >= 1 || !c->spec.stop_by_closing_stdin;
        if (kill_now && !c->kill_sent) {
          logger_->warn("{}: still running, SIGKILL", c->spec.name);
          ::kill(-c->status.pid, SIGKILL);
          c->kill_sent = true;
        } else if (!kill_now && !c->term_sent) {
          logger_->warn("{}: remote stop timed out, SIGTERM to ssh", c->spec.name);
          ::kill(-c->status.pid, SIGTERM);
          c->term_sent = true;
        }
      }
      phase = forced ? 2 : phase + 1;
      deadline = Clock::now() + timeout;
    }
    int wait_ms = ms_until(deadline, Clock::now());
    if (blind) wait_ms = std::min(wait_ms, kFallbackPollMs);
    ::poll(fds.data(), fds.size(), wait_ms);
    std::uint64_t drained = 0;
    [[maybe_unused]] const auto n = ::read(wake_fd_, &drained, sizeof drained);
    for (auto& c : children_) {
      if (c->status.state == ChildState::kStopping) reap(*c);
    }
  }
}

}  // namespace sigtrack::launch

// A stand-in node for the launcher's tests: says it is ready, then runs until a signal or a set
// time, and ends as told. Arguments it does not know (the --deployment/--name that sig-launch
// passes to every node) are printed, not refused.
//
//   launch_test_child [--exit-after-ms N] [--exit-code C] [--raise SIG] [--ignore-term]
//                     [--term-exit-code C]
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

volatile sig_atomic_t g_term = 0;
extern "C" void on_term(int) { g_term = 1; }

}  // namespace

int main(int argc, char** argv) {
  long exit_after_ms = -1;
  int exit_code = 0;
  int raise_signal = 0;
  bool ignore_term = false;
  int term_exit_code = 0;
  std::string args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--exit-after-ms" && has_value) {
      exit_after_ms = std::atol(argv[++i]);
    } else if (a == "--exit-code" && has_value) {
      exit_code = std::atoi(argv[++i]);
    } else if (a == "--raise" && has_value) {
      raise_signal = std::atoi(argv[++i]);
    } else if (a == "--term-exit-code" && has_value) {
      term_exit_code = std::atoi(argv[++i]);
    } else if (a == "--ignore-term") {
      ignore_term = true;
    } else {
      args += " [" + a + "]";
    }
  }
  struct sigaction sa {};
  sa.sa_handler = ignore_term ? SIG_IGN : on_term;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  std::fprintf(stderr, "test-child pid=%d ready args:%s\n", static_cast<int>(getpid()),
               args.c_str());
  std::fflush(stderr);

  // Block SIGTERM around the check so that it cannot slip in between the check and the wait.
  sigset_t term, old;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  sigprocmask(SIG_BLOCK, &term, &old);
  long waited_ms = 0;
  while (g_term == 0 && (exit_after_ms < 0 || waited_ms < exit_after_ms)) {
    if (exit_after_ms < 0) {
      sigsuspend(&old);  // until a signal
    } else {
      sigprocmask(SIG_SETMASK, &old, nullptr);
      usleep(1000);
      ++waited_ms;
      sigprocmask(SIG_BLOCK, &term, nullptr);
    }
  }
  if (g_term != 0) {
    std::fprintf(stderr, "test-child pid=%d got SIGTERM, exit %d\n", static_cast<int>(getpid()),
                 term_exit_code);
    return term_exit_code;
  }
  if (raise_signal != 0) {
    signal(raise_signal, SIG_DFL);
    raise(raise_signal);
  }
  std::fprintf(stderr, "test-child pid=%d exit %d\n", static_cast<int>(getpid()), exit_code);
  return exit_code;
}

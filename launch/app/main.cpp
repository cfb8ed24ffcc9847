// sig-launch: starts the nodes of a deployment, here or on the hosts the deployment names.
//
//   sig-launch plan [--launch F] [--deployment F] [--only a,b]   what would run where
//   sig-launch up   [--launch F] [--deployment F] [--only a,b] [--run-dir D]
//   sig-launch up --supervisor.max_restarts 3                    any key of the launch file
//
// `up` supervises every node (deploy/launch-*.yaml, `supervisor:`): logs per node in the run
// folder, restarts with back-off, Ctrl-C or SIGTERM stops all (SIGTERM, then SIGKILL). Exit
// status: 0 after a requested stop with every node stopped; 1 when a node failed for good or
// exited with an error; 2 for a configuration error (file:line:key on stderr).
#include <signal.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "sigtrack/config/config.hpp"
#include "sigtrack/launch/launch_plan.hpp"
#include "sigtrack/launch/node_command.hpp"
#include "sigtrack/launch/supervisor.hpp"

namespace {

using namespace sigtrack;
namespace fs = std::filesystem;

std::atomic<launch::Supervisor*> g_supervisor{nullptr};

extern "C" void on_stop_signal(int) {
  if (auto* s = g_supervisor.load()) s->request_stop();
}

fs::path self_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

// deploy/ beside the config: $SIGTRACK_DEPLOY_DIR, an installed tree's share/sigtrack/deploy,
// else the source tree this build came from.
fs::path default_deploy_dir() {
  if (const char* env = std::getenv("SIGTRACK_DEPLOY_DIR"); env != nullptr && *env != '\0')
    return env;
  const auto installed = self_dir().parent_path() / "share" / "sigtrack" / "deploy";
  if (fs::exists(installed / "launch-local.yaml")) return installed;
  return fs::path(SIGTRACK_SOURCE_DEPLOY_DIR).lexically_normal();
}

// The config dir of the local nodes: $SIGTRACK_CONFIG_DIR if set, an installed tree's
// share/sigtrack/config, else the source tree's config/ (what the nodes of this build use).
fs::path default_node_config_dir() {
  if (const char* env = std::getenv("SIGTRACK_CONFIG_DIR"); env != nullptr && *env != '\0')
    return env;
  const auto installed = self_dir().parent_path() / "share" / "sigtrack" / "config";
  if (fs::exists(installed / "deployment.yaml")) return installed;
  return SIGTRACK_SOURCE_CONFIG_DIR;
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  for (const char c : text + ",") {
    if (c == ',') {
      if (!item.empty()) out.push_back(item);
      item.clear();
    } else if (c != ' ') {
      item += c;
    }
  }
  return out;
}

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

struct Options {
  std::string launch_file;
  std::string deployment;
  std::string only;
  std::string run_dir;
  std::string log_level = "info";
  bool skip_missing = false;
};

launch::LaunchPlan load_plan(const Options& o, const std::vector<std::string>& extras) {
  launch::PlanDefaults defaults;
  defaults.bin_dir = self_dir();
  defaults.config_dir = default_node_config_dir();
  std::optional<fs::path> deployment;
  if (!o.deployment.empty()) deployment = o.deployment;
  return launch::load_launch_plan(o.launch_file, defaults, deployment,
                                  config::parse_overrides(extras));
}

int run_plan(const Options& o, const std::vector<std::string>& extras) {
  const auto plan = load_plan(o, extras);
  // Without --only the disabled nodes are listed too (marked), to show the whole file.
  std::vector<const launch::LaunchNode*> nodes;
  if (o.only.empty()) {
    for (const auto& n : plan.nodes) nodes.push_back(&n);
  } else {
    nodes = launch::select_nodes(plan, split_commas(o.only));
  }
  std::cout << launch::describe_plan(plan, nodes);
  for (const auto* n : nodes) {
    const auto& host = plan.host_of(*n);
    if (host.local && !fs::exists(n->program)) {
      std::cout << "missing: " << n->program << " (not built or not installed)\n";
    }
  }
  return 0;
}

int run_up(const Options& o, const std::vector<std::string>& extras) {
  const auto plan = load_plan(o, extras);
  const auto nodes = launch::select_nodes(plan, split_commas(o.only));
  if (nodes.empty()) throw std::invalid_argument("no node to start (all disabled?)");

  std::vector<std::string> missing;
  std::vector<launch::ProcessSpec> specs;
  for (const auto* n : nodes) {
    if (plan.host_of(*n).local && !fs::exists(n->program)) {
      missing.push_back(n->program);
      if (o.skip_missing) continue;
    }
    specs.push_back(launch::node_process(plan, *n));
  }
  if (!missing.empty() && !o.skip_missing) {
    std::string list;
    for (const auto& m : missing) list += "\n  " + m;
    throw std::runtime_error("not built or not installed:" + list +
                             "\n(build them, or start without them: --skip-missing)");
  }
  if (specs.empty()) throw std::runtime_error("none of the selected nodes' programs exists");

  const fs::path run_dir =
      o.run_dir.empty() ? fs::path("sigtrack-run-" + utc_stamp()) : fs::path(o.run_dir);
  fs::create_directories(run_dir);
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto file =
      std::make_shared<spdlog::sinks::basic_file_sink_mt>((run_dir / "launch.log").string());
  auto logger = std::make_shared<spdlog::logger>("launch", spdlog::sinks_init_list{console, file});
  logger->set_level(spdlog::level::from_str(o.log_level));
  logger->flush_on(spdlog::level::trace);
  std::ofstream(run_dir / "plan.txt") << launch::describe_plan(plan, nodes);
  for (const auto& m : missing) logger->warn("skipped (missing): {}", m);
  logger->info("run folder {}: {} node(s), logs in <node>.log", fs::absolute(run_dir).string(),
               specs.size());

  launch::Supervisor supervisor(plan.supervisor, std::move(specs), run_dir, logger);
  g_supervisor.store(&supervisor);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGHUP, &sa, nullptr);
  // A node's log is a file, but ssh children may close pipes: never die of SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);

  const auto result = supervisor.run();
  g_supervisor.store(nullptr);

  bool failed = false;
  for (const auto& c : result.children) {
    const std::string exit = c.last_exit ? c.last_exit->describe() : "never ran";
    const bool bad =
        c.state == launch::ChildState::kGaveUp ||
        (c.state == launch::ChildState::kExited && c.last_exit && !c.last_exit->success());
    failed = failed || bad;
    (bad ? logger->error("{}: {} ({}, restarts {}){}{}", c.name, launch::to_string(c.state), exit,
                         c.restarts, c.last_error.empty() ? "" : ": ", c.last_error)
         : logger->info("{}: {} ({}, restarts {})", c.name, launch::to_string(c.state), exit,
                        c.restarts));
  }
  logger->info("sig-launch: done ({})", failed ? "with failures" : "clean");
  return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sig-launch: start the sigtrack nodes of a deployment, here or over ssh"};
  app.allow_extras();
  app.require_subcommand(1);
  Options o;
  o.launch_file = (default_deploy_dir() / "launch-local.yaml").string();
  app.add_option("--launch", o.launch_file, "Launch file (deploy/launch-*.yaml)")
      ->capture_default_str();
  app.add_option("--deployment", o.deployment,
                 "Deployment file instead of the one the launch file names");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  app.footer(
      "Any other --key VALUE overrides a key of the launch file, e.g. --supervisor.max_restarts "
      "3.");

  auto* plan_cmd = app.add_subcommand("plan", "Print what would run where, and exit");
  plan_cmd->allow_extras();
  plan_cmd->add_option("--only", o.only, "Only these nodes (comma-separated)");
  auto* up_cmd = app.add_subcommand("up", "Start and supervise the nodes until Ctrl-C");
  up_cmd->allow_extras();
  up_cmd->add_option("--only", o.only, "Only these nodes (comma-separated)");
  up_cmd->add_option("--run-dir", o.run_dir,
                     "Folder for the logs (default: ./sigtrack-run-<UTC time>)");
  up_cmd->add_flag("--skip-missing", o.skip_missing,
                   "Start the others when a node's program is not built");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  std::vector<std::string> extras = app.remaining(true);
  try {
    if (spdlog::level::from_str(o.log_level) == spdlog::level::off && o.log_level != "off") {
      throw std::invalid_argument(
          "--log-level: expected trace, debug, info, warn, error, "
          "critical or off, got '" +
          o.log_level + "'");
    }
    if (*plan_cmd) return run_plan(o, extras);
    return run_up(o, extras);
  } catch (const config::ConfigError& e) {
    std::cerr << "sig-launch: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sig-launch: " << e.what() << "\n";
    return 1;
  }
}

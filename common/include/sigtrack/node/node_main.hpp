#pragma once
// The same command line on every executable (DESIGN.md, "Command lines"):
//
//   --config FILE       the node's parameter file (default: <config dir>/<node>.yaml)
//   --deployment FILE   who runs where, the shared key (default: <config dir>/deployment.yaml)
//   --log-level LEVEL   trace, debug, info, warn, error, critical, off
//   --name NAME         this instance's node name (default: the program's node)
//   --help
//   --some.key VALUE    override any key of the parameter file; --deployment.x.y VALUE overrides
//                       the deployment file
//
// <config dir> is $SIGTRACK_CONFIG_DIR, else the source tree's config/ this build came from.
// A main() is `return run_node_main(argc, argv, program);`: errors in the configuration exit with
// status 2 and a message naming file, line and key; other failures exit 1; a clean stop exits 0.

#include <spdlog/logger.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/config/deployment.hpp"
#include "sigtrack/node/node_runtime.hpp"

namespace sigtrack::node {

struct CommonOptions {
  std::string config_path;
  std::string deployment_path;
  std::string log_level = "info";
  std::string name;
  std::string listen;  // host:port, overrides the deployment's endpoint for this instance
  bool deployment_given = false;  // --deployment on the command line beats node.deployment
  bool name_given = false;
};

class NodeContext {
 public:
  NodeContext(std::string program, CommonOptions common, std::vector<config::Override> overrides,
              bool config_required);

  const std::string& program() const { return program_; }
  const std::string& name() const { return common_.name; }
  const CommonOptions& common() const { return common_; }
  std::shared_ptr<spdlog::logger> logger() const { return logger_; }
  spdlog::logger& log() const { return *logger_; }

  // The parameter file (with overrides applied). An absent optional file reads as empty.
  config::Section params() const { return params_.root(); }
  // Call once every parameter is read: unknown keys (typos) are errors naming file and line.
  void check_params() const { params_.check_all_keys_used(); }

  // The parameter file's `node` section: cycle and status period (paper 2, Table 2).
  double cycle_ms() const { return cycle_ms_; }

  // The deployment and shared key are loaded on first use: offline batch runs need neither.
  const config::Deployment& deployment();
  // The node runtime (network, clock sync, status), created on first use.
  NodeRuntime& runtime();

 private:
  std::string program_;
  CommonOptions common_;
  std::vector<config::Override> param_overrides_;
  std::vector<config::Override> deployment_overrides_;
  config::ConfigDocument params_;
  std::shared_ptr<spdlog::logger> logger_;
  std::optional<config::Deployment> deployment_;
  std::unique_ptr<NodeRuntime> runtime_;
  double cycle_ms_ = 0;
  std::chrono::milliseconds status_interval_{1000};
};

struct NodeProgram {
  std::string program;          // executable name, e.g. "sig-sound"
  std::string node;             // default node name, e.g. "sound"
  std::string summary;          // first line of --help
  bool config_required = true;  // tools may run without a parameter file
  // Adds the program's own flags and subcommands (CLI11).
  std::function<void(CLI::App&)> add_options;
  // The program's body; its return value is the exit status.
  std::function<int(NodeContext&)> run;
};

int run_node_main(int argc, char** argv, const NodeProgram& program);

// The directory holding config/*.yaml: $SIGTRACK_CONFIG_DIR or the build's source config/.
std::filesystem::path default_config_dir();
// A logger named after the node, writing to stderr; throws std::invalid_argument for a bad level.
std::shared_ptr<spdlog::logger> make_node_logger(const std::string& name, const std::string& level);
// "host:port" → pair; throws std::invalid_argument with what was expected.
std::pair<std::string, std::uint16_t> parse_host_port(const std::string& text);

}  // namespace sigtrack::node

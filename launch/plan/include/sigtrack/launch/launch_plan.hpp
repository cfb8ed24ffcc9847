#pragma once
// The launch plan: which node runs where, as which executable, with which arguments. Read from a
// launch file (deploy/launch-local.yaml, deploy/launch-lan.yaml) that names a deployment file
// (config/deployment*.yaml: nodes, hosts, ports, who subscribes to whom) and adds what the nodes
// themselves do not need to know:
//
//   deployment: ../config/deployment-lan.yaml   # relative to the launch file
//   supervisor: {restart: on-failure, restart_initial_ms: 500, ...}   (launch_types.hpp)
//   hosts:                                      # how to reach a deployment host; absent: local
//     - address: 192.168.10.11                  # as written in the deployment's nodes.<n>.host
//       ssh: sigtrack@sig-audition              # ssh destination
//       ssh_program: ssh                        # the client (tests use a stand-in)
//       ssh_options: [-o, BatchMode=yes]
//       bin_dir: /usr/bin                       # the installed package, or a build tree's bin/
//       config_dir: /usr/share/sigtrack/config  # $SIGTRACK_CONFIG_DIR there
//       deployment: /etc/sigtrack/deployment-lan.yaml   # the deployment file as that host sees it
//   nodes:                                      # launched nodes; others of the deployment are not
//     sound: {executable: sig-sound, args: [--input, "alsa:sigtrack_mics"], enable: true}
//
// In `args`, ${LAUNCH_DIR} is the launch file's folder (local hosts only) and ${CONFIG_DIR} the
// node host's config_dir (e.g. `--input sim:${CONFIG_DIR}/scenes/paper2-two-speakers.yaml`).
//
// A node runs on the host its deployment entry names (or the launch entry's `host:`). A host with
// an `ssh:` entry is remote; a host without one must be this machine (a loopback address,
// `localhost`, or listed with `local: true`), else the plan is refused with the node's file:line.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/config/deployment.hpp"
#include "sigtrack/launch/launch_types.hpp"

namespace sigtrack::launch {

// How one deployment host is reached and laid out.
struct HostAccess {
  std::string address;          // the deployment's host string
  bool local = false;           // this machine (no ssh)
  std::string ssh_destination;  // [user@]host, remote only
  std::string ssh_program = "ssh";
  std::vector<std::string> ssh_options;
  // Remote paths are plain strings (they name files on that host); local ones are resolved.
  std::string bin_dir;     // empty: the launcher's own bin dir (local) / $PATH (remote)
  std::string config_dir;  // empty: the node's default ($SIGTRACK_CONFIG_DIR unset)
  std::string deployment;  // empty: the same path as the launcher's deployment file
};

struct LaunchNode {
  std::string name;
  std::string executable;         // as written (default sig-<name>)
  std::vector<std::string> args;  // after the common ones (--deployment, --name)
  bool enabled = true;
  std::string host;            // where it runs (deployment host unless the launch file says)
  std::uint16_t port = 0;      // its deployment port (for the plan printout)
  std::size_t host_index = 0;  // into LaunchPlan::hosts
  std::string program;         // the executable's path on its host (bin_dir/executable)
};

struct LaunchPlan {
  std::filesystem::path launch_file;
  std::filesystem::path deployment_file;  // absolute
  config::Deployment deployment;
  SupervisorSettings supervisor;
  std::vector<HostAccess> hosts;  // every host a launched node uses, in first-use order
  std::vector<LaunchNode> nodes;  // in the launch file's order

  const HostAccess& host_of(const LaunchNode& node) const { return hosts.at(node.host_index); }
  const LaunchNode* find(std::string_view name) const;
};

// What the launcher knows of this machine (injected so the plan stays testable).
struct PlanDefaults {
  std::filesystem::path bin_dir;  // where this launcher's own executables are
  // $SIGTRACK_CONFIG_DIR of local nodes and ${CONFIG_DIR} (empty: left to the nodes).
  std::filesystem::path config_dir;
  std::vector<std::string> local_hosts = {"127.0.0.1", "::1", "localhost"};
};

// Reads a launch file (plus `--key value` overrides of it) and the deployment it names, or
// `deployment_override` instead. Every problem is a config::ConfigError with file, line and key:
// unknown keys, a launch node the deployment does not have, a host that is neither local nor
// reachable by ssh, a bad supervisor value, and any error of the deployment file itself.
LaunchPlan load_launch_plan(const std::filesystem::path& launch_file, const PlanDefaults& defaults,
                            const std::optional<std::filesystem::path>& deployment_override = {},
                            const std::vector<config::Override>& overrides = {});

// The nodes to start: the enabled ones, or exactly those named in `only` (enabled or not).
// An unknown name in `only` is a std::invalid_argument listing the plan's nodes.
std::vector<const LaunchNode*> select_nodes(const LaunchPlan& plan,
                                            const std::vector<std::string>& only);

}  // namespace sigtrack::launch

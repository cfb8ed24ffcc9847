// The launch plan: a launch file plus the deployment file it names.

#include "sigtrack/launch/launch_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace sigtrack::launch {

namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kMaxMs = 3'600'000;  // an hour: anything longer is a unit mistake

SupervisorSettings read_supervisor(const config::Section& s) {
  SupervisorSettings v;
  const std::string mode = s.get_choice("restart", "on-failure", {"never", "on-failure", "always"});
  v.restart = mode == "never"    ? RestartMode::kNever
              : mode == "always" ? RestartMode::kAlways
                                 : RestartMode::kOnFailure;
  v.restart_initial_ms =
      s.get_in_range<std::uint32_t>("restart_initial_ms", v.restart_initial_ms, 1, kMaxMs);
  // A factor below 1 would shrink the wait after each crash: no back-off at all.
  v.restart_factor = s.get_in_range<double>("restart_factor", v.restart_factor, 1.0, 100.0);
  v.restart_max_ms = s.get_in_range<std::uint32_t>("restart_max_ms", v.restart_max_ms, 1, kMaxMs);
  if (v.restart_max_ms < v.restart_initial_ms) {
    throw s.error("restart_max_ms",
                  fmt::format("must be at least restart_initial_ms ({} ms)", v.restart_initial_ms));
  }
  v.max_restarts = s.get_in_range<std::uint32_t>("max_restarts", v.max_restarts, 0, 1'000'000);
  v.stable_after_ms =
      s.get_in_range<std::uint32_t>("stable_after_ms", v.stable_after_ms, 1, kMaxMs);
  v.stop_timeout_ms =
      s.get_in_range<std::uint32_t>("stop_timeout_ms", v.stop_timeout_ms, 1, kMaxMs);
  v.status_interval_ms =
      s.get_in_range<std::uint32_t>("status_interval_ms", v.status_interval_ms, 0, kMaxMs);
  v.no_restart_exit_codes =
      s.get<std::vector<int>>("no_restart_exit_codes", v.no_restart_exit_codes);
  for (std::size_t i = 0; i < v.no_restart_exit_codes.size(); ++i) {
    const int code = v.no_restart_exit_codes[i];
    if (code < 1 || code > 255) {
      throw s.error_at_element("no_restart_exit_codes", i,
                               fmt::format("{} is not a failing exit status (1..255)", code));
    }
  }
  return v;
}

struct HostEntry {
  HostAccess access;
  config::Section section;
};

HostEntry read_host(const config::Section& s) {
  HostAccess h;
  h.address = s.required<std::string>("address");
  if (h.address.empty() || h.address.find_first_of(" \t") != std::string::npos) {
    throw s.error("address", fmt::format("'{}' is not a host name or address", h.address));
  }
  const auto ssh = s.optional<std::string>("ssh");
  h.local = s.get<bool>("local", false);
  if (ssh.has_value() == h.local) {
    throw s.error(ssh ? "ssh" : "address",
                  fmt::format("host '{}': give either ssh: [user@]host (a remote host) or "
                              "local: true (this machine), not {}",
                              h.address, ssh ? "both" : "neither"));
  }
  if (ssh) {
    if (ssh->empty() || ssh->front() == '-' || ssh->find_first_of(" \t") != std::string::npos) {
      throw s.error("ssh", fmt::format("'{}' is not an ssh destination ([user@]host)", *ssh));
    }
    h.ssh_destination = *ssh;
    h.ssh_program = s.get("ssh_program", "ssh");
    h.ssh_options = s.get<std::vector<std::string>>("ssh_options", {});
    // Remote paths name files on that host: not resolved here.
    h.bin_dir = s.get("bin_dir", "");
    h.config_dir = s.get("config_dir", "");
    h.deployment = s.get("deployment", "");
  } else {
    if (const auto p = s.optional_path("bin_dir"))
      h.bin_dir = fs::absolute(*p).lexically_normal().string();
    if (const auto p = s.optional_path("config_dir"))
      h.config_dir = fs::absolute(*p).lexically_normal().string();
    if (const auto p = s.optional_path("deployment"))
      h.deployment = fs::absolute(*p).lexically_normal().string();
  }
  return {h, s};
}

std::string names_of(const std::vector<config::NodeEndpoint>& nodes) {
  std::vector<std::string_view> names;
  for (const auto& n : nodes) names.push_back(n.name);
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

const LaunchNode* LaunchPlan::find(std::string_view name) const {
  const auto it =
      std::find_if(nodes.begin(), nodes.end(), [&](const LaunchNode& n) { return n.name == name; });
  return it == nodes.end() ? nullptr : &*it;
}

LaunchPlan load_launch_plan(const fs::path& launch_file, const PlanDefaults& defaults,
                            const std::optional<fs::path>& deployment_override,
                            const std::vector<config::Override>& overrides) {
  config::ConfigDocument doc = config::load_config_file(launch_file);
  doc.apply_overrides(overrides);
  const config::Section root = doc.root();

  LaunchPlan plan;
  plan.launch_file = launch_file;
  // Read even when overridden, so that the key is not reported as unknown.
  const auto written = root.optional_path("deployment");
  if (deployment_override) {
    plan.deployment_file = fs::absolute(*deployment_override).lexically_normal();
  } else if (written) {
    plan.deployment_file = fs::absolute(*written).lexically_normal();
  } else {
    throw root.error("deployment",
                     "missing: the deployment file (config/deployment*.yaml) "
                     "this launch file starts");
  }
  plan.deployment = config::load_deployment_file(plan.deployment_file);

  if (const auto s = root.optional_section("supervisor")) plan.supervisor = read_supervisor(*s);

  std::vector<HostEntry> hosts;
  if (root.has("hosts")) {
    for (const auto& s : root.section_list("hosts")) {
      HostEntry entry = read_host(s);
      for (const auto& other : hosts) {
        if (other.access.address == entry.access.address) {
          throw s.error("address", fmt::format("host '{}' is listed twice", entry.access.address));
        }
      }
      hosts.push_back(std::move(entry));
    }
  }

  const config::Section nodes = root.section("nodes");
  if (nodes.keys().empty()) throw root.error("nodes", "a launch file names at least one node");
  for (const auto& name : nodes.keys()) {
    const config::Section s = nodes.section(name);
    const config::NodeEndpoint* endpoint = plan.deployment.find(name);
    if (endpoint == nullptr) {
      throw nodes.error(
          name, fmt::format("'{}' is not a node of the deployment {} (nodes: {})", name,
                            plan.deployment_file.string(), names_of(plan.deployment.nodes)));
    }
    LaunchNode node;
    node.name = name;
    node.port = endpoint->port;
    node.enabled = s.get<bool>("enable", true);
    const auto args = s.get<std::vector<std::string>>("args", {});
    node.host = s.get("host", endpoint->host.c_str());

    // The host: listed in hosts:, else one of this machine's names.
    auto it = std::find_if(hosts.begin(), hosts.end(),
                           [&](const HostEntry& h) { return h.access.address == node.host; });
    if (it == hosts.end()) {
      const auto& local = defaults.local_hosts;
      if (std::find(local.begin(), local.end(), node.host) == local.end()) {
        const std::string msg = fmt::format(
            "node '{}' runs on host '{}', which is not this machine: add "
            "'- {{address: {}, ssh: USER@HOST}}' to hosts: (or local: true "
            "if it is this machine)",
            name, node.host, node.host);
        throw s.has("host") ? s.error("host", msg) : s.error(msg);
      }
      HostAccess h;
      h.address = node.host;
      h.local = true;
      hosts.push_back({h, s});
      it = hosts.end() - 1;
    }
    const HostAccess& host = it->access;

    // The plan's hosts: those the launched nodes use, in first-use order.
    auto used = std::find_if(plan.hosts.begin(), plan.hosts.end(),
                             [&](const HostAccess& h) { return h.address == host.address; });
    if (used == plan.hosts.end()) {
      plan.hosts.push_back(host);
      used = plan.hosts.end() - 1;
      if (used->local) {
        if (used->bin_dir.empty()) used->bin_dir = defaults.bin_dir.string();
        if (used->config_dir.empty() && !defaults.config_dir.empty()) {
          used->config_dir = defaults.config_dir.string();
        }
      }
    }
    node.host_index = static_cast<std::size_t>(used - plan.hosts.begin());

    const std::string default_exe = "sig-" + name;
    node.executable = s.get("executable", default_exe.c_str());
    if (node.executable.empty()) throw s.error("executable", "names no program");
    if (node.executable.find('/') != std::string::npos) {
      // A path: relative to the launch file on this machine; as written on a remote host.
      node.program = used->local
                         ? fs::absolute(s.required_path("executable")).lexically_normal().string()
                         : node.executable;
    } else if (used->bin_dir.empty()) {
      node.program = node.executable;  // remote, found in $PATH there
    } else {
      node.program = (fs::path(used->bin_dir) / node.executable).string();
    }
    // ${LAUNCH_DIR} and ${CONFIG_DIR} in arguments (inputs, databases) name the launch file's
    // folder and the node host's config folder, so a launch file works from any directory.
    const std::string launch_dir =
        fs::absolute(launch_file).lexically_normal().parent_path().string();
    for (std::size_t i = 0; i < args.size(); ++i) {
      std::string a = args[i];
      if (a.find("${CONFIG_DIR}") != std::string::npos && used->config_dir.empty()) {
        throw s.error_at_element(
            "args", i,
            fmt::format("uses ${{CONFIG_DIR}}, but host '{}' has no config_dir", used->address));
      }
      if (!used->local && a.find("${LAUNCH_DIR}") != std::string::npos) {
        throw s.error_at_element("args", i,
                                 "uses ${LAUNCH_DIR} (a folder of this machine) on a remote host");
      }
      for (const auto& [var, value] :
           {std::pair<std::string, std::string>{"${LAUNCH_DIR}", launch_dir},
            {"${CONFIG_DIR}", used->config_dir}}) {
        for (auto pos = a.find(var); pos != std::string::npos;
             pos = a.find(var, pos + value.size())) {
          a.replace(pos, var.size(), value);
        }
      }
      node.args.push_back(std::move(a));
    }
    plan.nodes.push_back(std::move(node));
  }
  doc.check_all_keys_used();
  return plan;
}

std::vector<const LaunchNode*> select_nodes(const LaunchPlan& plan,
                                            const std::vector<std::string>& only) {
  std::vector<const LaunchNode*> out;
  if (only.empty()) {
    for (const auto& n : plan.nodes) {
      if (n.enabled) out.push_back(&n);
    }
    return out;
  }
  std::set<std::string> wanted;
  for (const auto& name : only) {
    if (plan.find(name) == nullptr) {
      std::vector<std::string_view> names;
      for (const auto& n : plan.nodes) names.push_back(n.name);
      throw std::invalid_argument(
          fmt::format("--only: '{}' is not a node of the launch file {} "
                      "(nodes: {})",
                      name, plan.launch_file.string(), fmt::join(names, ", ")));
    }
    wanted.insert(name);
  }
  for (const auto& n : plan.nodes) {
    if (wanted.count(n.name) != 0) out.push_back(&n);
  }
  return out;
}

}  // namespace sigtrack::launch

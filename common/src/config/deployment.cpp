// The deployment file and the shared key.

#include "sigtrack/config/deployment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace sigtrack::config {

namespace {

constexpr std::uint32_t kMaxMs = 3'600'000;  // an hour: anything longer is a unit mistake

NodeEndpoint read_node(const Section& nodes, const std::string& name) {
  const Section s = nodes.section(name);
  NodeEndpoint node;
  node.name = name;
  node.host = s.required<std::string>("host");
  if (node.host.empty() || node.host.find_first_of(" \t") != std::string::npos) {
    throw s.error("host", fmt::format("'{}' is not a host name or address", node.host));
  }
  node.port = static_cast<std::uint16_t>(s.required_in_range<int>("port", 1, 65535));
  node.subscribes = s.get<std::vector<std::string>>("subscribes", {});
  return node;
}

TransportSettings read_transport(const Section& s) {
  TransportSettings t;
  t.max_frame_bytes =
      s.get_in_range<std::uint32_t>("max_frame_bytes", t.max_frame_bytes, 1024, 1u << 30);
  t.max_queue_frames =
      s.get_in_range<std::uint32_t>("max_queue_frames", t.max_queue_frames, 1, 1'000'000);
  t.max_queue_bytes = s.get_in_range<std::uint64_t>("max_queue_bytes", t.max_queue_bytes, 1024,
                                                    std::uint64_t{1} << 34);
  t.heartbeat_interval_ms =
      s.get_in_range<std::uint32_t>("heartbeat_interval_ms", t.heartbeat_interval_ms, 1, kMaxMs);
  t.heartbeat_timeout_ms =
      s.get_in_range<std::uint32_t>("heartbeat_timeout_ms", t.heartbeat_timeout_ms, 1, kMaxMs);
  t.reconnect_min_ms =
      s.get_in_range<std::uint32_t>("reconnect_min_ms", t.reconnect_min_ms, 1, kMaxMs);
  t.reconnect_max_ms =
      s.get_in_range<std::uint32_t>("reconnect_max_ms", t.reconnect_max_ms, 1, kMaxMs);
  if (t.max_queue_bytes < t.max_frame_bytes) {
    throw s.error("max_queue_bytes",
                  fmt::format("{} bytes cannot hold one frame of max_frame_bytes ({})",
                              t.max_queue_bytes, t.max_frame_bytes));
  }
  if (t.heartbeat_timeout_ms <= t.heartbeat_interval_ms) {
    throw s.error("heartbeat_timeout_ms",
                  fmt::format("must be longer than heartbeat_interval_ms ({} ms), or every peer "
                              "times out between two heartbeats",
                              t.heartbeat_interval_ms));
  }
  if (t.reconnect_max_ms < t.reconnect_min_ms) {
    throw s.error("reconnect_max_ms",
                  fmt::format("must be at least reconnect_min_ms ({} ms)", t.reconnect_min_ms));
  }
  return t;
}

ClockSyncSettings read_clock_sync(const Section& s) {
  ClockSyncSettings c;
  c.interval_ms = s.get_in_range<std::uint32_t>("interval_ms", c.interval_ms, 1, kMaxMs);
  c.window_samples = s.get_in_range<std::uint32_t>("window_samples", c.window_samples, 1, 100000);
  return c;
}

std::string node_list(const std::vector<NodeEndpoint>& nodes) {
  std::vector<std::string_view> names;
  for (const auto& n : nodes) names.push_back(n.name);
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

const NodeEndpoint* Deployment::find(std::string_view name) const {
  const auto it = std::find_if(nodes.begin(), nodes.end(),
                               [&](const NodeEndpoint& n) { return n.name == name; });
  return it == nodes.end() ? nullptr : &*it;
}

std::vector<std::string> Deployment::subscribers_of(std::string_view name) const {
  std::vector<std::string> out;
  for (const auto& n : nodes) {
    if (std::find(n.subscribes.begin(), n.subscribes.end(), name) != n.subscribes.end()) {
      out.push_back(n.name);
    }
  }
  return out;
}

Deployment load_deployment(const Section& section) {
  Deployment d;
  const Section nodes = section.section("nodes");
  for (const auto& name : nodes.keys()) d.nodes.push_back(read_node(nodes, name));
  if (d.nodes.empty()) throw section.error("nodes", "a deployment needs at least one node");

  std::map<std::string, std::string> endpoint_owner;  // "host:port" -> node
  for (const auto& node : d.nodes) {
    const Section s = nodes.section(node.name);
    const std::string endpoint = fmt::format("{}:{}", node.host, node.port);
    if (const auto [it, fresh] = endpoint_owner.emplace(endpoint, node.name); !fresh) {
      throw s.error("port",
                    fmt::format("{} is already node '{}''s endpoint", endpoint, it->second));
    }
    std::set<std::string_view> seen;
    for (std::size_t i = 0; i < node.subscribes.size(); ++i) {
      const std::string& peer = node.subscribes[i];
      if (peer == node.name) {
        throw s.error_at_element("subscribes", i, "a node does not subscribe to itself");
      }
      if (d.find(peer) == nullptr) {
        throw s.error_at_element("subscribes", i,
                                 fmt::format("'{}' is not a node of this deployment (nodes: {})",
                                             peer, node_list(d.nodes)));
      }
      if (!seen.insert(peer).second) {
        throw s.error_at_element("subscribes", i, fmt::format("'{}' is listed twice", peer));
      }
    }
  }

  // The association host by default (DESIGN.md, "Time"): it is where the streams are compared.
  d.time_master = section.get("time_master", "association");
  if (d.find(d.time_master) == nullptr) {
    throw section.error("time_master",
                        fmt::format("'{}' is not a node of this deployment (nodes: {})",
                                    d.time_master, node_list(d.nodes)));
  }

  const Section auth = section.section("auth");
  const auto key_file = auth.optional_path("key_file");
  const auto key_env = auth.optional<std::string>("key_env");
  if (key_file.has_value() == key_env.has_value()) {
    throw auth.error(
        "set exactly one of key_file (a file holding the shared key) and key_env "
        "(an environment variable holding it)");
  }
  if (key_env && key_env->empty()) throw auth.error("key_env", "names no variable");
  d.auth.key_file = key_file.value_or(std::filesystem::path());
  d.auth.key_env = key_env.value_or("");

  if (const auto transport = section.optional_section("transport")) {
    d.transport = read_transport(*transport);
  }
  if (const auto clock_sync = section.optional_section("clock_sync")) {
    d.clock_sync = read_clock_sync(*clock_sync);
  }
  return d;
}

Deployment load_deployment_file(const std::filesystem::path& path,
                                const std::vector<Override>& overrides) {
  ConfigDocument doc = load_config_file(path);
  doc.apply_overrides(overrides);
  Deployment d = load_deployment(doc.root());
  doc.check_all_keys_used();
  return d;
}

namespace {

[[noreturn]] void key_file_error(const std::filesystem::path& path, std::string detail) {
  throw ConfigError(path.string(), 0, 0, "auth.key_file", std::move(detail));
}

std::string read_key_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) key_file_error(path, "key file not found");
  if (!std::filesystem::is_regular_file(status)) key_file_error(path, "is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    key_file_error(path, fmt::format("key file cannot be opened: {}", std::strerror(errno)));
  }
  std::string key;
  std::string line;
  int key_lines = 0;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r");
    key = line.substr(first, last - first + 1);
    ++key_lines;
  }
  if (in.bad()) {
    key_file_error(path, fmt::format("key file cannot be read: {}", std::strerror(errno)));
  }
  if (key_lines == 0) key_file_error(path, "holds no key (only comments or blank lines)");
  if (key_lines > 1) {
    key_file_error(path, fmt::format("holds {} key lines; a key file holds one", key_lines));
  }
  if (key.size() < kMinSharedKeyBytes) {
    key_file_error(path, fmt::format("the key is {} bytes; at least {} are needed", key.size(),
                                     kMinSharedKeyBytes));
  }
  return key;
}

[[noreturn]] void key_env_error(std::string detail) {
  throw ConfigError("environment", 0, 0, "auth.key_env", std::move(detail));
}

std::string read_key_env(const std::string& variable) {
  const char* value = std::getenv(variable.c_str());
  if (value == nullptr) key_env_error(fmt::format("variable {} is not set", variable));
  std::string key(value);
  if (key.empty()) key_env_error(fmt::format("variable {} is empty", variable));
  if (key.size() < kMinSharedKeyBytes) {
    key_env_error(fmt::format("variable {} holds {} bytes; at least {} are needed", variable,
                              key.size(), kMinSharedKeyBytes));
  }
  return key;
}

}  // namespace

std::string load_shared_key(const AuthSettings& auth) {
  if (!auth.key_env.empty()) return read_key_env(auth.key_env);
  if (!auth.key_file.empty()) return read_key_file(auth.key_file);
  throw ConfigError("deployment", 0, 0, "auth", "no shared key configured (key_file or key_env)");
}

}  // namespace sigtrack::config

#pragma once
// The deployment file (config/deployment.yaml): which node runs where, who subscribes to whom,
// the time master, the shared key and the transport limits every node applies alike.
//
//   time_master: association
//   auth: {key_file: dev.key}            # or {key_env: SIGTRACK_KEY}
//   transport: {max_queue_frames: 256, ...}
//   clock_sync: {interval_ms: 1000, window_samples: 8}
//   nodes:
//     sound: {host: 127.0.0.1, port: 7101, subscribes: [motor]}
//     ...

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/config/config.hpp"

namespace sigtrack::config {

// The eight modules of paper 2 (Section 3). A deployment may name extra peers (a recorder: `bag`).
inline constexpr std::string_view kNodeNames[] = {"sound",       "face",      "speaker", "stereo",
                                                  "association", "attention", "motor",   "viewer"};

// Shorter keys are refused: HMAC with a guessable key authenticates nothing.
inline constexpr std::size_t kMinSharedKeyBytes = 16;

struct NodeEndpoint {
  std::string name;
  std::string host;  // name or address to connect to (and, on its own host, to listen on)
  std::uint16_t port = 0;
  std::vector<std::string> subscribes;  // nodes whose topics this node receives
};

// Exactly one of the two is set.
struct AuthSettings {
  // Resolved: relative to the deployment file's folder (or to the current directory when given
  // on the command line).
  std::filesystem::path key_file;
  std::string key_env;  // name of an environment variable holding the key
};

// Defaults are the values shipped in config/deployment.yaml; a file may leave any of them out.
struct TransportSettings {
  std::uint32_t max_frame_bytes = 1u << 20;    // largest payload accepted from a peer
  std::uint32_t max_queue_frames = 256;        // per subscriber; oldest dropped beyond
  std::uint64_t max_queue_bytes = 8ull << 20;  // per subscriber; oldest dropped beyond
  std::uint32_t heartbeat_interval_ms = 500;
  std::uint32_t heartbeat_timeout_ms = 2000;  // silence after which a peer is dropped
  std::uint32_t reconnect_min_ms = 100;       // back-off doubles from min to max
  std::uint32_t reconnect_max_ms = 5000;
};

struct ClockSyncSettings {
  std::uint32_t interval_ms =
      50;  // between four-timestamp exchanges once synced (see clock_sync.hpp)
  std::uint32_t window_samples = 1200;  // recent exchanges kept (60 s at 50 ms)
};

struct Deployment {
  std::vector<NodeEndpoint> nodes;  // in file order
  std::string time_master;
  AuthSettings auth;
  TransportSettings transport;
  ClockSyncSettings clock_sync;

  // nullptr if there is no such node.
  const NodeEndpoint* find(std::string_view name) const;
  // Names of the nodes that subscribe to `name` (who may connect to its port), in file order.
  std::vector<std::string> subscribers_of(std::string_view name) const;
};

// Reads and checks a deployment: at least one node; unique names and host:port pairs; port in
// 1..65535; every `subscribes` entry names another node, once; time_master (default
// "association") names a node; exactly one of auth.key_file and auth.key_env; transport and
// clock_sync values in range and consistent (timeout > interval, min <= max back-off, a
// largest frame fits the queue). Errors are ConfigErrors at the offending value.
Deployment load_deployment(const Section& section);

// Convenience: load_config_file + overrides + load_deployment + check_all_keys_used.
Deployment load_deployment_file(const std::filesystem::path& path,
                                const std::vector<Override>& overrides = {});

// The shared key's bytes. A key file holds one line (the key, at least kMinSharedKeyBytes long;
// surrounding spaces and the line end are not part of it); lines starting with '#' and blank
// lines are comments. A key variable's value is the key as is. A missing, unreadable, empty or
// short key is a ConfigError naming the file or the variable, never the key.
std::string load_shared_key(const AuthSettings& auth);

}  // namespace sigtrack::config

#pragma once
// Settings shared by publishers and subscribers. The node runtime fills them from the deployment
// file (config/deployment.yaml, section `transport`); tests set them directly.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sigtrack/wire/frame.hpp"

namespace sigtrack::transport {

struct TransportOptions {
  std::string node_name;  // who we are in hellos and challenges
  std::string key;        // shared secret for HMAC-SHA256; must not be empty
  std::vector<std::string>
      allowed_peers;  // publisher: node names it serves; empty = any authenticated peer
  std::uint32_t max_frame_bytes = wire::kDefaultMaxPayloadBytes;
  std::size_t max_queue_frames = 10'000;   // per subscriber; oldest dropped beyond it
  std::size_t max_queue_bytes = 8u << 20;  // per subscriber
  std::chrono::milliseconds heartbeat_interval{500};
  std::chrono::milliseconds heartbeat_timeout{3000};  // nothing heard for this long: drop the peer
  std::chrono::milliseconds handshake_timeout{2000};
  std::chrono::milliseconds reconnect_min{100};
  std::chrono::milliseconds reconnect_max{5000};
};

}  // namespace sigtrack::transport

#pragma once
// The publishing side of the brokerless pub/sub: a node listens on one port and serves every
// authenticated subscriber the topics it asked for in its hello.
//
// A slow subscriber never stalls the publisher: each peer has a bounded queue (frames and bytes);
// when it is full the oldest frame is dropped and counted. Motor commands are latest-wins: a new
// command replaces any command still waiting in a peer's queue. The publisher also answers
// time-sync requests, stamping them with its clock (on the time master, that is the shared base).

#include <spdlog/logger.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/transport/options.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::transport {

struct PeerStats {
  std::string node;     // authenticated name ("" while handshaking)
  std::string address;  // ip:port
  std::size_t queue_frames = 0;
  std::size_t queue_bytes = 0;
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;
};

struct PublisherStats {
  std::uint64_t published = 0;        // publish() calls
  std::uint64_t dropped = 0;          // frames dropped over all peers, ever
  std::uint64_t refused = 0;          // connections refused (auth, unknown node)
  std::uint64_t protocol_errors = 0;  // connections dropped for bad frames
  std::vector<PeerStats> peers;       // current connections
};

class Publisher {
 public:
  Publisher(boost::asio::io_context& io, TransportOptions options, std::string bind_host,
            std::uint16_t port, clock::Clock& clock, std::shared_ptr<spdlog::logger> logger);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Binds and starts accepting. Throws std::runtime_error naming the address if it cannot bind.
  void start();
  // Closes the listener and every connection.
  void stop();
  // The bound port (useful when constructed with port 0).
  std::uint16_t port() const;

  // Thread-safe; never blocks on the network. The frame is encoded once for all peers.
  void publish(v1::MessageType type, const google::protobuf::Message& message);
  template <typename T>
  void publish(const T& message) {
    publish(wire::message_type_v<T>, message);
  }
  // A frame already encoded (wire::encode_frame), e.g. replayed from a log.
  void publish_frame(v1::MessageType type, std::shared_ptr<const std::string> frame);

  // Waits until every peer's queue is written out (a clean shutdown flushes); false on timeout.
  bool wait_until_idle(std::chrono::milliseconds timeout);

  // Number of authenticated peers subscribed to `type`.
  std::size_t subscriber_count(v1::MessageType type) const;
  std::size_t subscriber_count() const;
  PublisherStats stats() const;
  // Frames waiting in the fullest peer queue (a replay tool paces itself by it).
  std::size_t deepest_queue_frames() const;

  class Session;  // one connection (internal)

 private:
  struct State;
  static void accept_loop(std::shared_ptr<State> state);
  std::shared_ptr<State> state_;
};

}  // namespace sigtrack::transport

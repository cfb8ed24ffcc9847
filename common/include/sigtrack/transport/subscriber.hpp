#pragma once
// The subscribing side: connects to one publisher's endpoint (from the deployment file),
// authenticates, asks for topics, and hands every event to a callback. Reconnects with
// exponential back-off when the link or the publisher goes away; heartbeats detect a dead peer.
// Optionally exchanges time-sync requests with the publisher (used with the time master).

#include <spdlog/logger.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/transport/options.hpp"

namespace sigtrack::transport {

struct Endpoint {
  std::string node;  // the publisher's node name; the challenge must carry it ("" = any)
  std::string host;
  std::uint16_t port = 0;
  std::string describe() const;
};

// Called on an I/O thread with the frame's payload and the parsed message (valid only during
// the call).
using EventHandler = std::function<void(v1::MessageType type, const std::string& payload,
                                        const google::protobuf::Message& message)>;
using ConnectionHandler = std::function<void(bool connected)>;
// A completed time-sync exchange: the reply (t1, t2, t3) and our receive time t4.
using TimeSyncHandler = std::function<void(const v1::TimeSyncReply& reply, clock::Nanos t4_ns)>;

struct SubscriberStats {
  bool connected = false;
  std::uint64_t connects = 0;       // successful handshakes
  std::uint64_t received = 0;       // events delivered
  std::uint64_t auth_failures = 0;  // refused by the publisher, or publisher failed our check
  std::uint64_t protocol_errors = 0;
};

class Subscriber {
 public:
  Subscriber(boost::asio::io_context& io, TransportOptions options, Endpoint endpoint,
             std::vector<v1::MessageType> topics, clock::Clock& clock,
             std::shared_ptr<spdlog::logger> logger);
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  // Set handlers before start(): events that arrive before a handler is set are not delivered
  // to it. (Setting one later is safe, just late.)
  void on_event(EventHandler handler);
  void on_connection(ConnectionHandler handler);
  void on_time_sync(TimeSyncHandler handler);
  // Send a time-sync request every `interval` while connected (0 = off). Thread-safe.
  void set_time_sync_interval(std::chrono::milliseconds interval);
  // Pause reading from the socket (tests: a subscriber that stops reading). Thread-safe.
  void set_paused(bool paused);

  void start();
  // Once stop() returns, no handler is running and none will run again (it waits for one that
  // is running, so do not call it while holding a lock that a handler takes). If connected, the
  // connection handler is told `false` from here. A handler may call stop() itself.
  void stop();
  SubscriberStats stats() const;

 private:
  struct State;
  class Connection;
  static void connect(std::shared_ptr<State> state);
  static void schedule_reconnect(std::shared_ptr<State> state);
  std::shared_ptr<State> state_;
};

}  // namespace sigtrack::transport

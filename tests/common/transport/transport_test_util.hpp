#pragma once
// Helpers for the transport tests: a captured logger, a running executor, a raw TCP client that
// speaks (or mis-speaks) the protocol by hand, and condition waits with a deadline.

#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "sigtrack/transport/auth.hpp"
#include "sigtrack/transport/options.hpp"
#include "sigtrack/wire/frame.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::transport::testing {

inline const std::string kKey = "test-key-0123456789abcdef";

// Waits for `cond` up to `timeout`, checking every millisecond.
inline bool wait_for(const std::function<bool()>& cond,
                     std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!cond()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

struct CapturedLog {
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink =
      std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000);
  std::shared_ptr<spdlog::logger> logger;
  explicit CapturedLog(const std::string& name)
      : logger(std::make_shared<spdlog::logger>(name, sink)) {
    logger->set_level(spdlog::level::debug);
  }
  bool contains(const std::string& text) const {
    for (const auto& line : sink->last_formatted())
      if (line.find(text) != std::string::npos) return true;
    return false;
  }
  bool eventually_contains(const std::string& text) const {
    return wait_for([&] { return contains(text); });
  }
  std::string all() const {
    std::string out;
    for (const auto& line : sink->last_formatted()) out += line;
    return out;
  }
};

inline TransportOptions options_for(const std::string& node, const std::string& key = kKey) {
  TransportOptions o;
  o.node_name = node;
  o.key = key;
  o.heartbeat_interval = std::chrono::milliseconds(100);
  o.heartbeat_timeout = std::chrono::milliseconds(1000);
  o.reconnect_min = std::chrono::milliseconds(20);
  o.reconnect_max = std::chrono::milliseconds(200);
  return o;
}

// A blocking TCP client for speaking the protocol by hand.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port) : socket_(io_) {
    socket_.connect({boost::asio::ip::make_address("127.0.0.1"), port});
    local_port_ = socket_.local_endpoint().port();
  }
  std::uint16_t local_port() const { return local_port_; }
  void close() {
    boost::system::error_code ignored;
    socket_.close(ignored);
  }
  void send_bytes(const std::string& bytes) {
    boost::asio::write(socket_, boost::asio::buffer(bytes));
  }
  void send(v1::MessageType type, const google::protobuf::Message& m) {
    send_bytes(wire::encode_frame(type, m));
  }

  // Reads one frame (blocking); nullopt on EOF/error.
  std::optional<wire::Frame> read_frame() {
    for (;;) {
      if (auto f = decoder_.next()) return f;
      std::array<char, 4096> buf;
      boost::system::error_code ec;
      const auto n = socket_.read_some(boost::asio::buffer(buf), ec);
      if (ec) return std::nullopt;
      decoder_.feed(std::string_view(buf.data(), n));
    }
  }

  // True once the server has closed our connection (reads until EOF; discards data).
  bool closed_by_peer(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    socket_.non_blocking(true);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::array<char, 4096> buf;
      boost::system::error_code ec;
      socket_.read_some(boost::asio::buffer(buf), ec);
      if (ec == boost::asio::error::would_block) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (ec) return true;  // EOF or reset
    }
    return false;
  }

  // Full handshake as `node` with `key`; returns true if accepted.
  bool handshake(const std::string& node, const std::string& key,
                 std::vector<v1::MessageType> topics = {}) {
    v1::Hello hello;
    hello.set_node(node);
    hello.set_protocol_version(wire::kProtocolVersion);
    const auto nonce = random_nonce();
    hello.set_client_nonce(nonce);
    for (auto t : topics) hello.add_topics(t);
    send(v1::HELLO, hello);
    auto f = read_frame();
    if (!f || f->type != v1::AUTH_CHALLENGE) return false;
    v1::AuthChallenge ch;
    ch.ParseFromString(f->payload);
    v1::AuthResponse resp;
    resp.set_client_mac(client_mac(key, ch.server_nonce(), nonce, node));
    send(v1::AUTH_RESPONSE, resp);
    f = read_frame();
    if (!f || f->type != v1::AUTH_RESULT) return false;
    v1::AuthResult result;
    result.ParseFromString(f->payload);
    return result.accepted();
  }

 private:
  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  wire::FrameDecoder decoder_;
  std::uint16_t local_port_ = 0;
};

inline v1::SoundEvent sound_event(std::uint64_t seq) {
  v1::SoundEvent e;
  e.mutable_header()->set_node("sound");
  e.mutable_header()->set_sequence(seq);
  e.set_f0_hz(200.0);
  return e;
}

}  // namespace sigtrack::transport::testing

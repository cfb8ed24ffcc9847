#include "sigtrack/transport/subscriber.hpp"

#include <array>
#include <atomic>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <deque>
#include <mutex>
#include <random>
#include <unordered_map>

#include "sigtrack/transport/auth.hpp"
#include "sigtrack/wire/frame.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::transport {

namespace asio = boost::asio;
using asio::ip::tcp;

std::string Endpoint::describe() const {
  return fmt::format("'{}' at {}:{}", node.empty() ? std::string("?") : node, host, port);
}

struct Subscriber::State {
  State(asio::io_context& io_in, TransportOptions opt, Endpoint ep, std::vector<v1::MessageType> t,
        clock::Clock& c, std::shared_ptr<spdlog::logger> log)
      : io(io_in),
        strand(asio::make_strand(io_in)),
        options(std::move(opt)),
        endpoint(std::move(ep)),
        topics(std::move(t)),
        clock(c),
        logger(std::move(log)),
        retry_timer(strand),
        backoff(options.reconnect_min) {}

  asio::io_context& io;
  asio::strand<asio::io_context::executor_type> strand;  // guards connection lifecycle
  TransportOptions options;
  Endpoint endpoint;
  std::vector<v1::MessageType> topics;
  clock::Clock& clock;
  std::shared_ptr<spdlog::logger> logger;
  asio::steady_timer retry_timer;
  std::chrono::milliseconds backoff;
  std::mt19937 rng{std::random_device{}()};

  EventHandler on_event;
  ConnectionHandler on_connection;
  TimeSyncHandler on_time_sync;
  std::atomic<std::int64_t> time_sync_interval_ms{0};
  std::atomic<bool> paused{false};
  std::atomic<bool> stopped{false};
  // Held while a user handler runs; stop() takes it, so once stop() returns no handler is running
  // and none will start (handlers check `stopped` under it). Recursive: a handler may call stop().
  std::recursive_mutex callback_mu;

  std::shared_ptr<Connection> current;  // strand only

  std::atomic<bool> connected{false};
  std::atomic<std::uint64_t> connects{0}, received{0}, auth_failures{0}, protocol_errors{0};
  bool logged_unreachable = false;  // strand only: log the first failure loudly, then quietly
};

class Subscriber::Connection : public std::enable_shared_from_this<Connection> {
 public:
  explicit Connection(std::shared_ptr<State> st)
      : st_(std::move(st)),
        socket_(st_->strand),
        timer_(st_->strand),
        resolver_(st_->strand),
        decoder_(st_->options.max_frame_bytes) {}

  void start() {
    resolver_.async_resolve(
        st_->endpoint.host, std::to_string(st_->endpoint.port),
        [self = shared_from_this()](boost::system::error_code ec,
                                    tcp::resolver::results_type results) {
          if (ec) {
            self->lost(fmt::format("cannot resolve host: {}", ec.message()), true);
            return;
          }
          asio::async_connect(self->socket_, results,
                              [self](boost::system::error_code ec2, const tcp::endpoint&) {
                                self->on_connect(ec2);
                              });
        });
    started_ns_ = st_->clock.now_ns();
    arm_timer();
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    timer_.cancel();
    resolver_.cancel();
  }

  void resume_reading() {
    if (!closed_ && reading_paused_) {
      reading_paused_ = false;
      // The silence was ours: do not blame the publisher for the time we did not read.
      last_rx_ns_ = st_->clock.now_ns();
      do_read();
    }
  }

 private:
  void on_connect(boost::system::error_code ec) {
    if (closed_) return;
    if (ec) {
      lost(fmt::format("cannot connect: {}", ec.message()), true);
      return;
    }
    boost::system::error_code ignored;
    // TCP's simultaneous open: connecting to a free port of the ephemeral range on this host can
    // be given that very port as the local one, and the socket connects to itself. It then holds
    // the publisher's port, so the publisher cannot listen there when it restarts (seen in
    // test_pubsub's restart case under CI load). Not a publisher: let go and retry.
    boost::system::error_code local_ec, remote_ec;
    const auto local = socket_.local_endpoint(local_ec);
    const auto remote = socket_.remote_endpoint(remote_ec);
    if (!local_ec && !remote_ec && local == remote) {
      lost("cannot connect: the socket connected to itself (nothing listens on the port)", true);
      return;
    }
    socket_.set_option(tcp::no_delay(true), ignored);
    client_nonce_ = random_nonce();
    v1::Hello hello;
    hello.set_node(st_->options.node_name);
    hello.set_protocol_version(wire::kProtocolVersion);
    hello.set_client_nonce(client_nonce_);
    for (auto t : st_->topics) hello.add_topics(t);
    send(v1::HELLO, hello);
    do_read();
  }

  void send(v1::MessageType type, const google::protobuf::Message& message) {
    out_.push_back(wire::encode_frame(type, message));
    if (out_.size() == 1) do_write();
  }

  void do_write() {
    asio::async_write(socket_, asio::buffer(out_.front()),
                      [self = shared_from_this()](boost::system::error_code ec, std::size_t) {
                        if (self->closed_) return;
                        if (ec) {
                          self->lost(fmt::format("write failed: {}", ec.message()), false);
                          return;
                        }
                        self->last_tx_ns_ = self->st_->clock.now_ns();
                        self->out_.pop_front();
                        if (!self->out_.empty()) self->do_write();
                      });
  }

  void do_read() {
    if (phase_ == Phase::kReady && st_->paused.load()) {
      reading_paused_ = true;  // the timer resumes us when unpaused
      return;
    }
    socket_.async_read_some(asio::buffer(buf_),
                            [self = shared_from_this()](boost::system::error_code ec,
                                                        std::size_t n) { self->on_read(ec, n); });
  }

  void on_read(boost::system::error_code ec, std::size_t n) {
    if (closed_) return;
    if (ec) {
      lost(ec == asio::error::eof ? std::string("publisher closed the connection")
                                  : fmt::format("read failed: {}", ec.message()),
           false);
      return;
    }
    const auto rx = st_->clock.now_ns();
    last_rx_ns_ = rx;
    if (!decoder_.feed(std::span<const std::uint8_t>(buf_.data(), n))) {
      protocol_error(wire::to_string(decoder_.error()));
      return;
    }
    while (auto frame = decoder_.next()) {
      handle(*frame, rx);
      if (closed_) return;
    }
    if (decoder_.error() != wire::FrameError::kNone) {
      protocol_error(wire::to_string(decoder_.error()));
      return;
    }
    do_read();
  }

  google::protobuf::Message* parsed(v1::MessageType type, const std::string& payload) {
    // One reusable message per type: no allocation per event once warmed up.
    auto& slot = messages_[type];
    if (!slot) slot = wire::new_message(type);
    if (!slot || !slot->ParseFromString(payload)) return nullptr;
    return slot.get();
  }

  void handle(const wire::Frame& frame, clock::Nanos rx_ns) {
    auto* message = parsed(frame.type, frame.payload);
    if (message == nullptr) {
      protocol_error(
          fmt::format("payload of a {} frame does not parse", v1::MessageType_Name(frame.type)));
      return;
    }
    if (phase_ == Phase::kAwaitChallenge) {
      if (frame.type == v1::AUTH_RESULT) {  // refused before the challenge (unknown node, version)
        refused(static_cast<const v1::AuthResult&>(*message).reason());
        return;
      }
      if (frame.type != v1::AUTH_CHALLENGE) {
        protocol_error(
            fmt::format("expected a challenge, got {}", v1::MessageType_Name(frame.type)));
        return;
      }
      const auto& ch = static_cast<const v1::AuthChallenge&>(*message);
      if (!st_->endpoint.node.empty() && ch.node() != st_->endpoint.node) {
        ++st_->auth_failures;
        lost(fmt::format("publisher says it is '{}', the deployment expects '{}'; refusing it",
                         ch.node(), st_->endpoint.node),
             false, true);
        return;
      }
      const auto expected =
          server_mac(st_->options.key, client_nonce_, ch.server_nonce(), ch.node());
      if (!macs_equal(expected, ch.server_mac())) {
        ++st_->auth_failures;
        lost("publisher failed authentication (wrong key); refusing it", false, true);
        return;
      }
      v1::AuthResponse response;
      response.set_client_mac(
          client_mac(st_->options.key, ch.server_nonce(), client_nonce_, st_->options.node_name));
      send(v1::AUTH_RESPONSE, response);
      phase_ = Phase::kAwaitResult;
      return;
    }
    if (phase_ == Phase::kAwaitResult) {
      if (frame.type != v1::AUTH_RESULT) {
        protocol_error(
            fmt::format("expected an auth result, got {}", v1::MessageType_Name(frame.type)));
        return;
      }
      const auto& result = static_cast<const v1::AuthResult&>(*message);
      if (!result.accepted()) {
        refused(result.reason());
        return;
      }
      phase_ = Phase::kReady;
      st_->backoff = st_->options.reconnect_min;
      st_->logged_unreachable = false;
      ++st_->connects;
      st_->logger->info("subscribed to {}", st_->endpoint.describe());
      std::lock_guard lock(st_->callback_mu);
      if (st_->stopped) return;
      st_->connected = true;
      if (st_->on_connection) st_->on_connection(true);
      return;
    }
    // Ready.
    switch (frame.type) {
      case v1::HEARTBEAT:
        return;
      case v1::TIME_SYNC_REPLY: {
        std::lock_guard lock(st_->callback_mu);
        if (!st_->stopped && st_->on_time_sync)
          st_->on_time_sync(static_cast<const v1::TimeSyncReply&>(*message), rx_ns);
        return;
      }
      default: {
        if (!wire::is_event_type(frame.type)) {
          protocol_error(
              fmt::format("unexpected {} from a publisher", v1::MessageType_Name(frame.type)));
          return;
        }
        std::lock_guard lock(st_->callback_mu);
        if (st_->stopped) return;
        ++st_->received;
        if (st_->on_event) st_->on_event(frame.type, frame.payload, *message);
      }
    }
  }

  void refused(const std::string& reason) {
    ++st_->auth_failures;
    lost(fmt::format("publisher refused us: {}", reason), false, true);
  }

  void protocol_error(const std::string& what) {
    ++st_->protocol_errors;
    lost(fmt::format("protocol error: {}", what), false, true);
  }

  void arm_timer() {
    timer_.expires_after(std::chrono::milliseconds(20));
    timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec || self->closed_) return;
      self->on_timer();
    });
  }

  // 20 ms tick: heartbeats, liveness, time-sync requests, unpausing.
  void on_timer() {
    const auto now = st_->clock.now_ns();
    const auto ms = clock::kNanosPerMilli;
    if (phase_ != Phase::kReady) {
      if (now - started_ns_ > (st_->options.handshake_timeout.count() + 3000) * ms) {
        lost("no answer to the hello (handshake timeout)", true);
        return;
      }
    } else {
      if (reading_paused_ && !st_->paused.load()) resume_reading();
      if (!reading_paused_ && now - last_rx_ns_ > st_->options.heartbeat_timeout.count() * ms) {
        lost(fmt::format("publisher silent for {} ms", (now - last_rx_ns_) / ms), false);
        return;
      }
      if (now - last_tx_ns_ >= st_->options.heartbeat_interval.count() * ms && out_.empty()) {
        v1::Heartbeat hb;
        hb.set_local_time_ns(now);
        send(v1::HEARTBEAT, hb);
      }
      const auto sync_ms = st_->time_sync_interval_ms.load();
      if (sync_ms > 0 && now - last_sync_ns_ >= sync_ms * ms) {
        last_sync_ns_ = now;
        v1::TimeSyncRequest req;
        req.set_id(++sync_id_);
        req.set_t1_ns(st_->clock.now_ns());
        send(v1::TIME_SYNC_REQUEST, req);
      }
    }
    arm_timer();
  }

  // The connection is over: log, tell the owner, reconnect later. `unreachable` failures (nothing
  // listening) are logged once at warn level, then at debug until it works again.
  void lost(const std::string& why, bool unreachable, bool serious = false) {
    if (closed_) return;
    const bool was_connected = phase_ == Phase::kReady;
    close();
    if (serious) {
      st_->logger->error("{}: {}", st_->endpoint.describe(), why);
    } else if (unreachable && st_->logged_unreachable) {
      st_->logger->debug("{}: {}", st_->endpoint.describe(), why);
    } else {
      st_->logger->warn("{}: {}; retrying", st_->endpoint.describe(), why);
      if (unreachable) st_->logged_unreachable = true;
    }
    if (was_connected) {
      std::lock_guard lock(st_->callback_mu);
      if (st_->connected.exchange(false) && !st_->stopped && st_->on_connection)
        st_->on_connection(false);
    }
    Subscriber::schedule_reconnect(st_);
  }

  enum class Phase { kAwaitChallenge, kAwaitResult, kReady };

  std::shared_ptr<State> st_;
  tcp::socket socket_;
  asio::steady_timer timer_;
  tcp::resolver resolver_;
  wire::FrameDecoder decoder_;
  std::array<std::uint8_t, 64 * 1024> buf_{};
  std::deque<std::string> out_;
  std::unordered_map<int, std::unique_ptr<google::protobuf::Message>> messages_;
  std::string client_nonce_;
  Phase phase_ = Phase::kAwaitChallenge;
  bool closed_ = false;
  bool reading_paused_ = false;
  clock::Nanos started_ns_ = 0, last_rx_ns_ = 0, last_tx_ns_ = 0, last_sync_ns_ = 0;
  std::uint64_t sync_id_ = 0;
};

Subscriber::Subscriber(asio::io_context& io, TransportOptions options, Endpoint endpoint,
                       std::vector<v1::MessageType> topics, clock::Clock& clock,
                       std::shared_ptr<spdlog::logger> logger)
    : state_(std::make_shared<State>(io, std::move(options), std::move(endpoint), std::move(topics),
                                     clock, std::move(logger))) {
  if (state_->options.key.empty())
    throw std::invalid_argument("subscriber '" + state_->options.node_name + "': empty shared key");
  for (auto t : state_->topics)
    if (!wire::is_event_type(t))
      throw std::invalid_argument(
          fmt::format("cannot subscribe to {}: not an event type", static_cast<int>(t)));
}

Subscriber::~Subscriber() { stop(); }

// Under callback_mu: a handler set after start() (NodeRuntime::subscribe starts at once) must
// not be swapped while the I/O thread reads it.
void Subscriber::on_event(EventHandler handler) {
  std::lock_guard lock(state_->callback_mu);
  state_->on_event = std::move(handler);
}
void Subscriber::on_connection(ConnectionHandler handler) {
  std::lock_guard lock(state_->callback_mu);
  state_->on_connection = std::move(handler);
}
void Subscriber::on_time_sync(TimeSyncHandler handler) {
  std::lock_guard lock(state_->callback_mu);
  state_->on_time_sync = std::move(handler);
}
void Subscriber::set_time_sync_interval(std::chrono::milliseconds interval) {
  state_->time_sync_interval_ms = interval.count();
}
void Subscriber::set_paused(bool paused) { state_->paused = paused; }

void Subscriber::start() {
  auto st = state_;
  asio::dispatch(st->strand, [st] { connect(st); });
}

void Subscriber::connect(std::shared_ptr<State> st) {
  if (st->stopped) return;
  st->current = std::make_shared<Connection>(st);
  st->current->start();
}

void Subscriber::schedule_reconnect(std::shared_ptr<State> st) {
  if (st->stopped) return;
  // Exponential back-off with jitter so a restarted publisher is not hit by all peers at once.
  std::uniform_real_distribution<double> jitter(0.8, 1.2);
  const auto wait = std::chrono::milliseconds(
      static_cast<std::int64_t>(static_cast<double>(st->backoff.count()) * jitter(st->rng)));
  st->backoff = std::min(st->backoff * 2, st->options.reconnect_max);
  st->retry_timer.expires_after(wait);
  st->retry_timer.async_wait([st](boost::system::error_code ec) {
    if (!ec) connect(st);
  });
}

void Subscriber::stop() {
  auto st = state_;
  if (st->stopped.exchange(true)) return;
  {
    // Waits for a handler that is running; none starts after this (they check `stopped`).
    std::lock_guard lock(st->callback_mu);
    if (st->connected.exchange(false) && st->on_connection) st->on_connection(false);
  }
  asio::post(st->strand, [st] {
    st->retry_timer.cancel();
    if (st->current) st->current->close();
    st->current.reset();
  });
}

SubscriberStats Subscriber::stats() const {
  SubscriberStats s;
  s.connected = state_->connected;
  s.connects = state_->connects;
  s.received = state_->received;
  s.auth_failures = state_->auth_failures;
  s.protocol_errors = state_->protocol_errors;
  return s;
}

}  // namespace sigtrack::transport

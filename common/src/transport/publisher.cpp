#include "sigtrack/transport/publisher.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bitset>
#include <boost/asio/bind_executor.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <deque>
#include <thread>

#include "details/peer_queue.hpp"
#include "details/rate_limited_log.hpp"
#include "sigtrack/transport/auth.hpp"
#include "sigtrack/wire/frame.hpp"

namespace sigtrack::transport {

namespace asio = boost::asio;
using asio::ip::tcp;

struct Publisher::State {
  State(asio::io_context& io_in, TransportOptions opt, std::string host, std::uint16_t p,
        clock::Clock& c, std::shared_ptr<spdlog::logger> log)
      : io(io_in),
        options(std::move(opt)),
        bind_host(std::move(host)),
        port(p),
        clock(c),
        logger(std::move(log)),
        acceptor(asio::make_strand(io_in)) {}

  asio::io_context& io;
  TransportOptions options;
  std::string bind_host;
  std::uint16_t port;
  clock::Clock& clock;
  std::shared_ptr<spdlog::logger> logger;
  tcp::acceptor acceptor;  // on its own strand: accept handlers and stop()'s close never overlap
  std::atomic<bool> stopped{false};

  mutable std::mutex mu;
  std::vector<std::shared_ptr<Session>> sessions;

  std::atomic<std::uint64_t> published{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> refused{0};
  std::atomic<std::uint64_t> protocol_errors{0};
  details::RateLimitedLog drop_log{std::chrono::seconds(5)};
};

class Publisher::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(std::shared_ptr<State> st, tcp::socket socket)
      : st_(std::move(st)),
        strand_(asio::make_strand(st_->io)),
        socket_(std::move(socket)),
        timer_(strand_),
        decoder_(st_->options.max_frame_bytes),
        queue_(st_->options.max_queue_frames, st_->options.max_queue_bytes) {
    boost::system::error_code ec;
    const auto remote = socket_.remote_endpoint(ec);
    address_ =
        ec ? std::string("?") : remote.address().to_string() + ":" + std::to_string(remote.port());
    socket_.set_option(tcp::no_delay(true), ec);
  }

  void start() {
    accepted_ns_ = st_->clock.now_ns();
    last_rx_ns_ = accepted_ns_;
    asio::dispatch(strand_, [self = shared_from_this()] {
      self->do_read();
      self->arm_timer();
    });
  }

  bool wants(v1::MessageType type) const {
    return ready_.load(std::memory_order_acquire) &&
           static_cast<std::size_t>(type) < topics_.size() &&
           topics_.test(static_cast<std::size_t>(type));
  }

  bool ready() const { return ready_.load(std::memory_order_acquire); }

  // Any thread. Bounded queue: oldest frames are dropped, never the publisher blocked.
  void enqueue(v1::MessageType type, std::shared_ptr<const std::string> frame) {
    std::size_t dropped_now = 0;
    std::uint64_t dropped_total = 0;
    {
      std::lock_guard lock(qmu_);
      if (closed_) return;
      dropped_now = queue_.push(type, std::move(frame));
      dropped_total = queue_.dropped();
      if (!writing_) {
        writing_ = true;
        asio::post(strand_, [self = shared_from_this()] { self->do_write(); });
      }
    }
    if (dropped_now > 0) {
      st_->dropped += dropped_now;
      if (st_->drop_log.should_log())
        st_->logger->warn(
            "subscriber '{}' at {} is not keeping up: {} frames dropped so far (queue limit {} "
            "frames / {} bytes)",
            peer_node_, address_, dropped_total, st_->options.max_queue_frames,
            st_->options.max_queue_bytes);
    }
  }

  // Clean end of a connection: write out what is queued, then send FIN and wait for the peer to
  // close its side. Closing at once could make the kernel answer unread heartbeats with a reset,
  // and a reset makes the peer's kernel discard events it has received but not yet read.
  void stop_gracefully() {
    asio::post(strand_, [self = shared_from_this()] { self->begin_drain(); });
  }

  PeerStats stats() const {
    PeerStats s;
    s.address = address_;
    std::lock_guard lock(qmu_);
    s.node = peer_node_copy_;
    s.queue_frames = queue_.frames();
    s.queue_bytes = queue_.bytes();
    s.sent = sent_;
    s.dropped = queue_.dropped();
    return s;
  }

  std::size_t queued_frames() const {
    std::lock_guard lock(qmu_);
    return queue_.frames();
  }

  bool idle() const {
    std::lock_guard lock(qmu_);
    return queue_.empty() && !writing_;
  }

 private:
  void send(v1::MessageType type, const google::protobuf::Message& message) {
    enqueue(type, std::make_shared<const std::string>(wire::encode_frame(type, message)));
  }

  void do_read() {
    socket_.async_read_some(
        asio::buffer(read_buf_),
        asio::bind_executor(
            strand_, [self = shared_from_this()](boost::system::error_code ec, std::size_t n) {
              self->on_read(ec, n);
            }));
  }

  void on_read(boost::system::error_code ec, std::size_t n) {
    if (closed_) return;
    if (draining_) {  // only waiting for the peer's FIN: discard what it still sends
      if (ec) {
        close();
      } else {
        do_read();
      }
      return;
    }
    if (ec) {
      if (ec == asio::error::eof || ec == asio::error::connection_reset) {
        if (decoder_.buffered_bytes() > 0) {
          fail(fmt::format("connection closed in the middle of a frame ({} bytes pending)",
                           decoder_.buffered_bytes()));
          return;
        }
        st_->logger->info("subscriber '{}' at {} disconnected", peer_node_, address_);
      } else if (ec != asio::error::operation_aborted) {
        st_->logger->warn("read from subscriber '{}' at {} failed: {}", peer_node_, address_,
                          ec.message());
      }
      close();
      return;
    }
    rx_ns_ = st_->clock.now_ns();
    last_rx_ns_ = rx_ns_;
    if (!decoder_.feed(std::span<const std::uint8_t>(read_buf_.data(), n))) {
      fail(wire::to_string(decoder_.error()));
      return;
    }
    while (auto frame = decoder_.next()) {
      handle(*frame);
      if (closed_) return;
    }
    if (decoder_.error() != wire::FrameError::kNone) {
      fail(wire::to_string(decoder_.error()));
      return;
    }
    do_read();
  }

  void handle(const wire::Frame& frame) {
    auto message = wire::new_message(frame.type);
    if (!message || !message->ParseFromString(frame.payload)) {
      fail(fmt::format("payload of a {} frame does not parse", v1::MessageType_Name(frame.type)));
      return;
    }
    switch (phase_) {
      case Phase::kAwaitHello:
        if (frame.type != v1::HELLO) {
          fail(fmt::format("expected a hello, got {}", v1::MessageType_Name(frame.type)));
          return;
        }
        on_hello(static_cast<const v1::Hello&>(*message));
        return;
      case Phase::kAwaitResponse:
        if (frame.type != v1::AUTH_RESPONSE) {
          fail(fmt::format("expected an auth response, got {}", v1::MessageType_Name(frame.type)));
          return;
        }
        on_auth_response(static_cast<const v1::AuthResponse&>(*message));
        return;
      case Phase::kReady:
        if (frame.type == v1::HEARTBEAT) return;
        if (frame.type == v1::TIME_SYNC_REQUEST) {
          const auto& req = static_cast<const v1::TimeSyncRequest&>(*message);
          v1::TimeSyncReply reply;
          reply.set_id(req.id());
          reply.set_t1_ns(req.t1_ns());
          reply.set_t2_ns(rx_ns_);
          reply.set_t3_ns(st_->clock.now_ns());
          send(v1::TIME_SYNC_REPLY, reply);
          return;
        }
        fail(fmt::format("unexpected {} from a subscriber", v1::MessageType_Name(frame.type)));
        return;
      case Phase::kClosing:
        return;
    }
  }

  void on_hello(const v1::Hello& hello) {
    peer_node_ = hello.node();
    {
      std::lock_guard lock(qmu_);
      peer_node_copy_ = peer_node_;
    }
    if (hello.protocol_version() != wire::kProtocolVersion) {
      refuse(fmt::format("protocol version {} (this node speaks {})", hello.protocol_version(),
                         wire::kProtocolVersion));
      return;
    }
    if (hello.node().empty()) {
      refuse("hello without a node name");
      return;
    }
    const auto& allowed = st_->options.allowed_peers;
    if (!allowed.empty() &&
        std::find(allowed.begin(), allowed.end(), hello.node()) == allowed.end()) {
      refuse(fmt::format("unknown node '{}' (not in this node's deployment)", hello.node()));
      return;
    }
    if (hello.client_nonce().size() != kNonceBytes) {
      fail(fmt::format("hello nonce of {} bytes, expected {}", hello.client_nonce().size(),
                       kNonceBytes));
      return;
    }
    for (int t : hello.topics()) {
      if (!wire::is_event_type(static_cast<v1::MessageType>(t))) {
        fail(fmt::format("hello asks for topic {}, which is not an event type", t));
        return;
      }
      requested_.set(static_cast<std::size_t>(t));
    }
    client_nonce_ = hello.client_nonce();
    server_nonce_ = random_nonce();
    v1::AuthChallenge challenge;
    challenge.set_node(st_->options.node_name);
    challenge.set_server_nonce(server_nonce_);
    challenge.set_server_mac(
        server_mac(st_->options.key, client_nonce_, server_nonce_, st_->options.node_name));
    phase_ = Phase::kAwaitResponse;
    send(v1::AUTH_CHALLENGE, challenge);
  }

  void on_auth_response(const v1::AuthResponse& response) {
    const auto expected = client_mac(st_->options.key, server_nonce_, client_nonce_, peer_node_);
    if (!macs_equal(expected, response.client_mac())) {
      refuse("authentication failed (wrong key)");
      return;
    }
    topics_ = requested_;
    phase_ = Phase::kReady;
    v1::AuthResult result;
    result.set_accepted(true);
    // Queue the result before any event can be: publish() on another thread starts sending
    // events to this peer the moment ready_ is set.
    send(v1::AUTH_RESULT, result);
    ready_.store(true, std::memory_order_release);
    std::string names;
    for (auto t : wire::all_event_types())
      if (topics_.test(static_cast<std::size_t>(t)))
        names += (names.empty() ? "" : ",") + std::string(wire::topic_name(t));
    st_->logger->info("subscriber '{}' at {} authenticated; topics: {}", peer_node_, address_,
                      names.empty() ? "(none)" : names);
  }

  void refuse(const std::string& reason) {
    ++st_->refused;
    st_->logger->warn("refused peer '{}' at {}: {}", peer_node_, address_, reason);
    v1::AuthResult result;
    result.set_accepted(false);
    result.set_reason(reason);
    phase_ = Phase::kClosing;
    close_after_write_ = true;
    send(v1::AUTH_RESULT, result);
  }

  void fail(const std::string& what) {
    ++st_->protocol_errors;
    st_->logger->warn("protocol error from peer '{}' at {}: {}; dropping the connection",
                      peer_node_, address_, what);
    close();
  }

  void do_write() {
    std::vector<asio::const_buffer> buffers;
    {
      std::lock_guard lock(qmu_);
      if (closed_) return;
      // Gather many small frames into one write: one syscall for hundreds of events.
      queue_.take(inflight_, 512, 1u << 20);
      if (inflight_.empty()) {
        writing_ = false;
        if (close_after_write_) {
          asio::post(strand_, [self = shared_from_this()] { self->close(); });
        } else if (draining_) {
          asio::post(strand_, [self = shared_from_this()] { self->finish_sending(); });
        }
        return;
      }
    }
    buffers.reserve(inflight_.size());
    for (const auto& f : inflight_) buffers.emplace_back(asio::buffer(*f));
    asio::async_write(socket_, buffers,
                      asio::bind_executor(strand_, [self = shared_from_this()](
                                                       boost::system::error_code ec, std::size_t) {
                        self->on_write(ec);
                      }));
  }

  void on_write(boost::system::error_code ec) {
    if (ec) {
      if (!closed_ && ec != asio::error::operation_aborted)
        st_->logger->warn("write to subscriber '{}' at {} failed: {}", peer_node_, address_,
                          ec.message());
      close();
      return;
    }
    last_tx_ns_ = st_->clock.now_ns();
    {
      std::lock_guard lock(qmu_);
      sent_ += inflight_.size();
    }
    inflight_.clear();
    do_write();
  }

  void arm_timer() {
    timer_.expires_after(st_->options.heartbeat_interval);
    timer_.async_wait([self = shared_from_this()](boost::system::error_code ec) {
      if (ec || self->closed_) return;
      self->on_timer();
    });
  }

  void begin_drain() {
    if (closed_ || draining_) return;
    draining_ = true;
    drain_started_ns_ = st_->clock.now_ns();
    ready_.store(false, std::memory_order_release);  // no new events for this peer
    bool busy = false;
    {
      std::lock_guard lock(qmu_);
      busy = writing_;
    }
    if (!busy) finish_sending();  // else do_write() calls it once the queue is empty
  }

  void finish_sending() {
    if (closed_) return;
    boost::system::error_code ec;
    socket_.shutdown(tcp::socket::shutdown_send, ec);
    if (ec) close();
  }

  void on_timer() {
    const auto now = st_->clock.now_ns();
    if (draining_) {
      // A peer that never closes its side is cut off after a second.
      if (now - drain_started_ns_ > clock::kNanosPerSecond) {
        close();
        return;
      }
      arm_timer();
      return;
    }
    const auto ms = [](clock::Nanos d) { return d / clock::kNanosPerMilli; };
    if (phase_ != Phase::kReady) {
      if (now - accepted_ns_ > st_->options.handshake_timeout.count() * clock::kNanosPerMilli) {
        st_->logger->warn("peer '{}' at {} did not finish the handshake within {} ms; dropping it",
                          peer_node_, address_, st_->options.handshake_timeout.count());
        close();
        return;
      }
    } else {
      if (now - last_rx_ns_ > st_->options.heartbeat_timeout.count() * clock::kNanosPerMilli) {
        st_->logger->warn("subscriber '{}' at {} silent for {} ms; dropping it", peer_node_,
                          address_, ms(now - last_rx_ns_));
        close();
        return;
      }
      if (now - last_tx_ns_ >= st_->options.heartbeat_interval.count() * clock::kNanosPerMilli &&
          idle()) {
        v1::Heartbeat hb;
        hb.set_local_time_ns(now);
        send(v1::HEARTBEAT, hb);
      }
    }
    arm_timer();
  }

  void close() {
    {
      std::lock_guard lock(qmu_);
      if (closed_) return;
      closed_ = true;
      queue_.clear();
    }
    ready_.store(false, std::memory_order_release);
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    timer_.cancel();
    auto self = shared_from_this();
    std::lock_guard lock(st_->mu);
    auto& v = st_->sessions;
    v.erase(std::remove(v.begin(), v.end(), self), v.end());
  }

  enum class Phase { kAwaitHello, kAwaitResponse, kReady, kClosing };

  std::shared_ptr<State> st_;
  asio::strand<asio::io_context::executor_type> strand_;
  tcp::socket socket_;
  asio::steady_timer timer_;
  wire::FrameDecoder decoder_;
  std::array<std::uint8_t, 64 * 1024> read_buf_{};
  std::string address_;

  // Strand-only state.
  Phase phase_ = Phase::kAwaitHello;
  std::string peer_node_;
  std::string client_nonce_, server_nonce_;
  std::bitset<64> requested_;
  clock::Nanos accepted_ns_ = 0, last_rx_ns_ = 0, last_tx_ns_ = 0, rx_ns_ = 0;
  bool draining_ = false;
  clock::Nanos drain_started_ns_ = 0;
  std::vector<std::shared_ptr<const std::string>> inflight_;

  // Published to other threads.
  std::bitset<64> topics_;  // written before ready_ is released
  std::atomic<bool> ready_{false};

  // Queue state, under qmu_.
  mutable std::mutex qmu_;
  details::PeerQueue queue_;
  bool writing_ = false;
  bool closed_ = false;
  bool close_after_write_ = false;
  std::uint64_t sent_ = 0;
  std::string peer_node_copy_;
};

Publisher::Publisher(asio::io_context& io, TransportOptions options, std::string bind_host,
                     std::uint16_t port, clock::Clock& clock,
                     std::shared_ptr<spdlog::logger> logger)
    : state_(std::make_shared<State>(io, std::move(options), std::move(bind_host), port, clock,
                                     std::move(logger))) {
  if (state_->options.key.empty())
    throw std::invalid_argument("publisher '" + state_->options.node_name + "': empty shared key");
}

Publisher::~Publisher() { stop(); }

void Publisher::start() {
  auto& st = *state_;
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(st.bind_host, ec);
  if (ec)
    throw std::runtime_error("publisher '" + st.options.node_name + "': bad bind address '" +
                             st.bind_host + "': " + ec.message());
  const tcp::endpoint endpoint(address, st.port);
  st.acceptor.open(endpoint.protocol(), ec);
  if (!ec) st.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) st.acceptor.bind(endpoint, ec);
  if (!ec) st.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error(fmt::format("publisher '{}': cannot listen on {}:{}: {}",
                                         st.options.node_name, st.bind_host, st.port,
                                         ec.message()));
  st.port = st.acceptor.local_endpoint().port();
  st.logger->info("publishing on {}:{}", st.bind_host, st.port);
  accept_loop(state_);
}

void Publisher::accept_loop(std::shared_ptr<State> st) {
  st->acceptor.async_accept(asio::make_strand(st->io),
                            [st](boost::system::error_code ec, tcp::socket socket) {
                              if (ec) {
                                if (ec != asio::error::operation_aborted && !st->stopped)
                                  st->logger->warn("accept failed: {}", ec.message());
                                if (st->stopped || ec == asio::error::operation_aborted) return;
                              } else {
                                auto session = std::make_shared<Session>(st, std::move(socket));
                                {
                                  // Checked under mu: stop() sets `stopped` before it takes the
                                  // sessions to close, so a peer accepted while stopping is either
                                  // closed here or in that list.
                                  std::lock_guard lock(st->mu);
                                  if (st->stopped) return;
                                  st->sessions.push_back(session);
                                }
                                session->start();
                              }
                              if (!st->stopped) accept_loop(st);
                            });
}

void Publisher::stop() {
  auto st = state_;
  if (st->stopped.exchange(true)) return;
  asio::post(st->acceptor.get_executor(), [st] {
    boost::system::error_code ignored;
    st->acceptor.close(ignored);
  });
  std::vector<std::shared_ptr<Session>> sessions;
  {
    std::lock_guard lock(st->mu);
    sessions = st->sessions;
  }
  for (auto& s : sessions) s->stop_gracefully();
}

std::uint16_t Publisher::port() const { return state_->port; }

bool Publisher::wait_until_idle(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool idle = true;
    {
      std::lock_guard lock(state_->mu);
      for (const auto& s : state_->sessions) idle = idle && s->idle();
    }
    if (idle) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(
        std::chrono::milliseconds(2));  // polling a drain, bounded by timeout
  }
}

void Publisher::publish(v1::MessageType type, const google::protobuf::Message& message) {
  publish_frame(type, std::make_shared<const std::string>(wire::encode_frame(type, message)));
}

void Publisher::publish_frame(v1::MessageType type, std::shared_ptr<const std::string> frame) {
  auto& st = *state_;
  ++st.published;
  std::lock_guard lock(st.mu);
  for (auto& s : st.sessions)
    if (s->wants(type)) s->enqueue(type, frame);
}

std::size_t Publisher::subscriber_count(v1::MessageType type) const {
  std::lock_guard lock(state_->mu);
  return static_cast<std::size_t>(std::count_if(state_->sessions.begin(), state_->sessions.end(),
                                                [type](const auto& s) { return s->wants(type); }));
}

std::size_t Publisher::subscriber_count() const {
  std::lock_guard lock(state_->mu);
  return static_cast<std::size_t>(std::count_if(state_->sessions.begin(), state_->sessions.end(),
                                                [](const auto& s) { return s->ready(); }));
}

std::size_t Publisher::deepest_queue_frames() const {
  std::lock_guard lock(state_->mu);
  std::size_t deepest = 0;
  for (const auto& s : state_->sessions) deepest = std::max(deepest, s->queued_frames());
  return deepest;
}

PublisherStats Publisher::stats() const {
  PublisherStats out;
  out.published = state_->published;
  out.dropped = state_->dropped;
  out.refused = state_->refused;
  out.protocol_errors = state_->protocol_errors;
  std::lock_guard lock(state_->mu);
  for (const auto& s : state_->sessions) out.peers.push_back(s->stats());
  return out;
}

}  // namespace sigtrack::transport

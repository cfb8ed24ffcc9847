// faults_delay_relay: a userspace TCP relay that delays what it forwards, for the fault tests (this
// kernel has no netem). It is a transparent proxy: in a network namespace, an nftables rule
// redirects the outgoing connections to other hosts to the relay's port
//   nft add rule ip faults out meta mark 0x1 return
//   nft add rule ip faults out ip daddr 10.232.0.0/24 tcp dport 7100-7199 redirect to :7999
// and the relay connects to the original destination (SO_ORIGINAL_DST) with its own connections
// marked (SO_MARK) so that they are not redirected again. Both directions of a connection are
// delayed: each chunk read is written delay_ms + U(-jitter_ms, +jitter_ms) after it arrived, but
// never before the chunk read before it (a TCP stream stays in order), i.e. a one-way link delay.
//
//   faults_delay_relay --port 7999 --delay-ms 50 --jitter-ms 20 --mark 1 [--seed 1]
//
// Prints "faults_delay_relay listening on port N" to stderr once it accepts connections; one line
// per connection; stops on SIGINT/SIGTERM.
#include <netinet/in.h>
#include <sys/socket.h>

#include <CLI/CLI.hpp>
#include <boost/asio.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <memory>
#include <random>
#include <string>

namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
// SO_ORIGINAL_DST of <linux/netfilter_ipv4.h>, which cannot be included next to <netinet/in.h>.
constexpr int kSoOriginalDst = 80;

struct Settings {
  std::uint16_t port = 7999;
  double delay_ms = 50;
  double jitter_ms = 0;
  int mark = 1;
  unsigned seed = 1;
};

class Delay {
 public:
  explicit Delay(const Settings& s) : s_(s), rng_(s.seed), u_(-s.jitter_ms, s.jitter_ms) {}
  Clock::duration sample() {
    const double ms = std::max(0.0, s_.delay_ms + (s_.jitter_ms > 0 ? u_(rng_) : 0.0));
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double, std::milli>(ms));
  }

 private:
  Settings s_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u_;
};

// One direction of a connection: reads from `from`, writes to `to` at each chunk's due time.
class Pump : public std::enable_shared_from_this<Pump> {
 public:
  Pump(std::shared_ptr<tcp::socket> from, std::shared_ptr<tcp::socket> to, Delay& delay)
      : from_(std::move(from)), to_(std::move(to)), delay_(delay), timer_(to_->get_executor()) {}
  void start() { read(); }

 private:
  void read() {
    from_->async_read_some(asio::buffer(buf_), [self = shared_from_this()](auto ec, std::size_t n) {
      if (ec) {
        self->eof_ = true;
        self->flush();
        return;
      }
      auto due = Clock::now() + self->delay_.sample();
      if (!self->queue_.empty() && due < self->queue_.back().first) due = self->queue_.back().first;
      self->queue_.emplace_back(due, std::string(self->buf_.data(), n));
      self->flush();
      self->read();
    });
  }
  void flush() {
    if (writing_) return;
    if (queue_.empty()) {
      if (eof_ && !closed_) {
        closed_ = true;
        boost::system::error_code ec;
        to_->shutdown(tcp::socket::shutdown_send, ec);
        from_->close(ec);
      }
      return;
    }
    writing_ = true;
    timer_.expires_at(queue_.front().first);
    timer_.async_wait([self = shared_from_this()](auto) {
      asio::async_write(*self->to_, asio::buffer(self->queue_.front().second),
                        [self](auto ec, std::size_t) {
                          self->writing_ = false;
                          self->queue_.pop_front();
                          if (ec) {
                            boost::system::error_code ignored;
                            self->from_->close(ignored);
                            self->to_->close(ignored);
                            self->queue_.clear();
                            return;
                          }
                          self->flush();
                        });
    });
  }

  std::shared_ptr<tcp::socket> from_, to_;
  Delay& delay_;
  asio::steady_timer timer_;
  std::array<char, 16384> buf_{};
  std::deque<std::pair<Clock::time_point, std::string>> queue_;
  bool writing_ = false, eof_ = false, closed_ = false;
};

void accept(tcp::acceptor& acceptor, Delay& delay, const Settings& s) {
  acceptor.async_accept([&](boost::system::error_code ec, tcp::socket client) {
    if (ec) {
      if (ec != asio::error::operation_aborted) accept(acceptor, delay, s);
      return;
    }
    sockaddr_in dst{};
    socklen_t len = sizeof dst;
    if (::getsockopt(client.native_handle(), SOL_IP, kSoOriginalDst, &dst, &len) != 0) {
      std::fprintf(stderr, "faults_delay_relay: no original destination (not redirected?)\n");
      accept(acceptor, delay, s);
      return;
    }
    const tcp::endpoint target(asio::ip::address_v4(ntohl(dst.sin_addr.s_addr)),
                               ntohs(dst.sin_port));
    auto in = std::make_shared<tcp::socket>(std::move(client));
    auto out = std::make_shared<tcp::socket>(acceptor.get_executor());
    out->open(tcp::v4());
    if (::setsockopt(out->native_handle(), SOL_SOCKET, SO_MARK, &s.mark, sizeof s.mark) != 0)
      std::perror("faults_delay_relay: SO_MARK");
    out->set_option(tcp::no_delay(true));
    in->set_option(tcp::no_delay(true));
    const auto from = in->remote_endpoint(ec);
    out->async_connect(target, [in, out, target, from, &delay](boost::system::error_code e) {
      if (e) {
        std::fprintf(stderr, "faults_delay_relay: %s -> %s: %s\n",
                     from.address().to_string().c_str(), target.address().to_string().c_str(),
                     e.message().c_str());
        boost::system::error_code ignored;
        in->close(ignored);
        return;
      }
      std::fprintf(stderr, "faults_delay_relay: %s:%u -> %s:%u\n",
                   from.address().to_string().c_str(), from.port(),
                   target.address().to_string().c_str(), target.port());
      std::make_shared<Pump>(in, out, delay)->start();
      std::make_shared<Pump>(out, in, delay)->start();
    });
    accept(acceptor, delay, s);
  });
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app("faults_delay_relay: a transparent TCP relay with delay and jitter (fault tests)");
  app.add_option("--port", s.port, "Port the nftables redirect points at");
  app.add_option("--delay-ms", s.delay_ms, "One-way delay added to each direction")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--jitter-ms", s.jitter_ms, "Uniform jitter, +/- this much")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--mark", s.mark, "SO_MARK of the relay's own connections (not redirected)");
  app.add_option("--seed", s.seed, "Seed of the jitter");
  CLI11_PARSE(app, argc, argv);
  try {
    asio::io_context io;
    Delay delay(s);
    tcp::acceptor acceptor(io, {tcp::v4(), s.port});
    asio::signal_set signals(io, SIGINT, SIGTERM);
    signals.async_wait([&](auto, int) { io.stop(); });
    accept(acceptor, delay, s);
    std::fprintf(stderr,
                 "faults_delay_relay listening on port %u (delay %.1f ms, jitter %.1f ms)\n",
                 acceptor.local_endpoint().port(), s.delay_ms, s.jitter_ms);
    io.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faults_delay_relay: %s\n", e.what());
    return 1;
  }
  return 0;
}

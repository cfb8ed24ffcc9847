// sig-probe: publishes or receives synthetic events over the real transport. Checks that an
// endpoint is reachable and authenticates, measures throughput and latency on a link, and drives
// the two-process transport tests.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>

#include "sigtrack/node/node_main.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
using std::chrono::milliseconds;

struct PublishOptions {
  std::uint64_t count = 100'000;
  double rate_hz = 0;  // 0 = as fast as possible
  std::size_t payload_bytes = 100;
  std::size_t wait_subscribers = 1;
  double wait_timeout_s = 30;
  double linger_s = 1;
};

struct SubscribeOptions {
  std::string from;
  std::string expect_node;
  std::vector<std::string> topics{"sound"};
  std::uint64_t count = 0;
  bool check_order = false;
  std::uint64_t stall_after = 0;
  double stall_s = 0;
  std::uint64_t min_connects = 1;
  double timeout_s = 60;
};

v1::SoundEvent make_event(std::size_t payload_bytes) {
  v1::SoundEvent e;
  e.set_f0_hz(220.0);
  e.mutable_header()->set_node("probe");
  e.mutable_header()->set_sequence(1);
  e.mutable_header()->set_capture_time_ns(1);
  e.mutable_header()->set_local_capture_time_ns(1);
  while (e.ByteSizeLong() + 14 <= payload_bytes) {  // a candidate is ~14 bytes on the wire
    auto* c = e.add_candidates();
    c->set_azimuth_deg(5.0 * e.candidates_size());
    c->set_belief(0.5);
  }
  return e;
}

int run_publish(node::NodeContext& ctx, const PublishOptions& o) {
  ctx.check_params();
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  rt.start();
  auto& pub = rt.publisher();
  auto& clk = rt.clock();
  const auto wait_deadline = clk.now_ns() + static_cast<clock::Nanos>(o.wait_timeout_s * 1e9);
  while (pub.subscriber_count(v1::SOUND_EVENT) < o.wait_subscribers) {
    if (rt.wait_for_stop(milliseconds(5))) return 0;
    if (clk.now_ns() > wait_deadline) {
      ctx.log().error("only {} of {} subscribers connected within {} s",
                      pub.subscriber_count(v1::SOUND_EVENT), o.wait_subscribers, o.wait_timeout_s);
      return 4;
    }
  }
  auto event = make_event(o.payload_bytes);
  ctx.log().info("publishing {} events of {} bytes at {}",
                 o.count == 0 ? std::string("endless") : std::to_string(o.count),
                 event.ByteSizeLong(),
                 o.rate_hz > 0 ? fmt::format("{} Hz", o.rate_hz) : std::string("full speed"));
  const auto start = clk.now_ns();
  std::uint64_t i = 0;
  while ((o.count == 0 || i < o.count) && !rt.stop_requested()) {
    if (o.rate_hz > 0) {
      const auto due = start + static_cast<clock::Nanos>(static_cast<double>(i) * 1e9 / o.rate_hz);
      if (due > clk.now_ns()) clk.sleep_until_ns(due);
    }
    rt.publish_event(event, clk.now_ns());
    ++i;
  }
  const double elapsed = static_cast<double>(clk.now_ns() - start) / 1e9;
  pub.wait_until_idle(milliseconds(static_cast<std::int64_t>(o.linger_s * 1000)));
  const auto stats = pub.stats();
  std::cout << fmt::format("published={} elapsed_s={:.3f} rate_hz={:.0f} dropped={} peers={}", i,
                           elapsed, static_cast<double>(i) / elapsed, stats.dropped,
                           stats.peers.size());
  for (const auto& p : stats.peers)
    std::cout << fmt::format(" peer.{}.dropped={}", p.node, p.dropped);
  std::cout << std::endl;
  rt.shutdown();
  return 0;
}

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return NAN;
  const auto k = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int run_subscribe(node::NodeContext& ctx, const SubscribeOptions& o) {
  ctx.check_params();
  const auto topics = wire::topics_from_names(o.topics);
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  rt.start();
  auto& clk = rt.clock();
  const auto [host, port] = node::parse_host_port(o.from);

  std::mutex mu;
  std::uint64_t received = 0, gaps = 0, expected_seq = 0;
  clock::Nanos first_ns = 0, last_ns = 0;
  std::vector<double> latency_us;
  latency_us.reserve(1 << 20);
  std::atomic<std::uint64_t> connects{0};
  std::atomic<transport::Subscriber*> sub_ptr{nullptr};  // set once subscribe() returns
  auto& sub = rt.subscribe(
      transport::Endpoint{o.expect_node, host, port}, topics,
      [&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
        const auto now = clk.now_ns();
        const auto* h = wire::header_of(m);
        std::lock_guard lock(mu);
        if (received++ == 0) first_ns = now;
        last_ns = now;
        // Same host: the sender's monotonic capture time is comparable with ours.
        latency_us.push_back(static_cast<double>(now - h->local_capture_time_ns()) / 1e3);
        if (expected_seq != 0 && h->sequence() != expected_seq) ++gaps;
        expected_seq = h->sequence() + 1;
        if (auto* s = sub_ptr.load();
            o.stall_after > 0 && received == o.stall_after && s != nullptr)
          s->set_paused(true);
      },
      [&](bool up) {
        if (!up) return;
        ++connects;
        std::lock_guard lock(mu);
        expected_seq = 0;  // a new publisher session starts its own sequence
      });
  sub_ptr = &sub;
  const auto deadline = clk.now_ns() + static_cast<clock::Nanos>(o.timeout_s * 1e9);
  clock::Nanos stalled_since = 0;
  int status = 0;
  for (;;) {
    if (rt.wait_for_stop(milliseconds(5))) break;
    std::uint64_t got = 0;
    {
      std::lock_guard lock(mu);
      got = received;
    }
    if (o.stall_after > 0 && got >= o.stall_after) {
      if (stalled_since == 0) stalled_since = clk.now_ns();
      if (static_cast<double>(clk.now_ns() - stalled_since) / 1e9 >= o.stall_s) break;
      continue;
    }
    if (o.count > 0 && got >= o.count && connects >= o.min_connects) break;
    if (clk.now_ns() > deadline) {
      ctx.log().error("timeout after {} s: received {} of {}, {} connections", o.timeout_s, got,
                      o.count, connects.load());
      status = 4;
      break;
    }
  }
  // Stop the subscription before reading the totals: its handler takes `mu` on the I/O thread,
  // which shutdown() joins, so holding `mu` across shutdown() would deadlock.
  rt.shutdown(milliseconds(100));
  std::lock_guard lock(mu);
  const double span_s = static_cast<double>(last_ns - first_ns) / 1e9;
  std::cout
      << fmt::format(
             "received={} connects={} gaps={} span_s={:.3f} rate_hz={:.0f} latency_us_p50={:.1f} "
             "latency_us_p99={:.1f} latency_us_p999={:.1f} latency_us_max={:.1f}",
             received, connects.load(), gaps, span_s,
             span_s > 0 ? static_cast<double>(received - 1) / span_s : 0.0,
             percentile(latency_us, 0.5), percentile(latency_us, 0.99),
             percentile(latency_us, 0.999), percentile(latency_us, 1.0))
      << std::endl;
  if (status == 0 && o.check_order && gaps > 0) {
    ctx.log().error("{} sequence gaps or reorderings", gaps);
    status = 3;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  PublishOptions pub;
  SubscribeOptions sub;
  CLI::App* publish_cmd = nullptr;
  CLI::App* subscribe_cmd = nullptr;
  node::NodeProgram program;
  program.program = "sig-probe";
  program.node = "probe";
  program.summary =
      "sig-probe: publish or receive synthetic events to test a link (throughput, latency, loss)";
  program.config_required = false;
  program.add_options = [&](CLI::App& app) {
    app.require_subcommand(1);
    publish_cmd = app.add_subcommand(
        "publish", "Publish synthetic sound events on --listen or the deployment port");
    publish_cmd->add_option("--count", pub.count, "Events to publish (0 = until stopped)")
        ->capture_default_str();
    publish_cmd->add_option("--rate", pub.rate_hz, "Events per second (0 = as fast as possible)")
        ->capture_default_str();
    publish_cmd->add_option("--payload-bytes", pub.payload_bytes, "Approximate event size")
        ->capture_default_str();
    publish_cmd
        ->add_option("--wait-subscribers", pub.wait_subscribers,
                     "Start once this many subscribers are in")
        ->capture_default_str();
    publish_cmd->add_option("--wait-timeout", pub.wait_timeout_s, "Seconds to wait for them")
        ->capture_default_str();
    publish_cmd->add_option("--linger", pub.linger_s, "Seconds to let queues drain at the end")
        ->capture_default_str();
    subscribe_cmd = app.add_subcommand("subscribe", "Receive events from a publisher and report");
    subscribe_cmd->add_option("--from", sub.from, "Publisher HOST:PORT")->required();
    subscribe_cmd->add_option("--expect-node", sub.expect_node,
                              "Publisher's node name (empty = any)");
    subscribe_cmd->add_option("--topics", sub.topics, "Topics to receive")->capture_default_str();
    subscribe_cmd->add_option("--count", sub.count,
                              "Exit after this many events (0 = until stopped)");
    subscribe_cmd->add_flag("--check-order", sub.check_order,
                            "Exit 3 if sequence numbers skip or go back");
    subscribe_cmd->add_option("--stall-after", sub.stall_after,
                              "Stop reading after this many events");
    subscribe_cmd->add_option("--stall-seconds", sub.stall_s, "...and stay connected this long");
    subscribe_cmd
        ->add_option("--min-connects", sub.min_connects, "Exit only after this many connections")
        ->capture_default_str();
    subscribe_cmd->add_option("--timeout", sub.timeout_s, "Seconds before giving up (exit 4)")
        ->capture_default_str();
  };
  program.run = [&](node::NodeContext& ctx) {
    if (publish_cmd->parsed()) return run_publish(ctx, pub);
    return run_subscribe(ctx, sub);
  };
  return node::run_node_main(argc, argv, program);
}

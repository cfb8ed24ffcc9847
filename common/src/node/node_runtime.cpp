#include "sigtrack/node/node_runtime.hpp"

#include <unistd.h>

#include <boost/asio/ip/address.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "sigtrack/wire/messages.hpp"

namespace sigtrack::node {

namespace asio = boost::asio;
using std::chrono::milliseconds;

// Both on one strand: their handlers re-arm them on an I/O thread, and shutdown() cancels them
// through the strand rather than touching them from its own thread at the same time.
struct NodeRuntime::Timers {
  explicit Timers(asio::io_context& io)
      : strand(asio::make_strand(io)), status(strand), signals(strand) {}
  asio::strand<asio::io_context::executor_type> strand;
  asio::steady_timer status;
  asio::signal_set signals;
};

transport::TransportOptions transport_options(const config::Deployment& deployment,
                                              const std::string& node, const std::string& key) {
  transport::TransportOptions o;
  o.node_name = node;
  o.key = key;
  const auto& t = deployment.transport;
  o.max_frame_bytes = t.max_frame_bytes;
  o.max_queue_frames = t.max_queue_frames;
  o.max_queue_bytes = t.max_queue_bytes;
  o.heartbeat_interval = milliseconds(t.heartbeat_interval_ms);
  o.heartbeat_timeout = milliseconds(t.heartbeat_timeout_ms);
  o.reconnect_min = milliseconds(t.reconnect_min_ms);
  o.reconnect_max = milliseconds(t.reconnect_max_ms);
  // A peer must be a node of the deployment: any other name is an unknown node.
  for (const auto& n : deployment.nodes) o.allowed_peers.push_back(n.name);
  return o;
}

NodeRuntime::NodeRuntime(RuntimeSettings settings)
    : settings_(std::move(settings)),
      clock_(settings_.clock != nullptr ? settings_.clock : &clock::SteadyClock::instance()),
      options_(transport_options(settings_.deployment, settings_.node_name, settings_.key)),
      executor_(settings_.io_threads),
      timers_(std::make_unique<Timers>(executor_.context())) {
  if (!settings_.logger) throw std::invalid_argument("NodeRuntime needs a logger");
  if (!is_time_master()) {
    clock::ClockSyncConfig cfg;
    cfg.window_samples = settings_.deployment.clock_sync.window_samples;
    estimator_ = std::make_unique<clock::ClockSyncEstimator>(*clock_, cfg);
  }
  start_ns_ = clock_->now_ns();
}

NodeRuntime::~NodeRuntime() { shutdown(milliseconds(200)); }

void NodeRuntime::start() {
  {
    std::lock_guard lock(mu_);
    if (started_) return;
    started_ = true;
  }
  executor_.start();
  asio::post(timers_->strand, [this] { arm_status_timer(); });
  if (!is_time_master()) start_clock_sync();
}

transport::Publisher& NodeRuntime::publisher() {
  std::lock_guard lock(mu_);
  if (!publisher_) {
    std::string host;
    std::uint16_t port = 0;
    if (settings_.listen_override) {
      std::tie(host, port) = *settings_.listen_override;
    } else {
      const auto* self = settings_.deployment.find(settings_.node_name);
      if (self == nullptr)
        throw std::runtime_error("node '" + settings_.node_name +
                                 "' is not in the deployment, so it has no port to publish on");
      host = self->host;
      port = self->port;
    }
    // A host name in the deployment is where peers reach us; we listen on all addresses unless
    // it is a literal loopback/IP address.
    boost::system::error_code ec;
    asio::ip::make_address(host, ec);
    const std::string bind = ec ? "0.0.0.0" : host;
    publisher_ = std::make_unique<transport::Publisher>(executor_.context(), options_, bind, port,
                                                        *clock_, settings_.logger);
    publisher_->start();
  }
  return *publisher_;
}

transport::Subscriber& NodeRuntime::subscribe(const std::string& node,
                                              std::vector<v1::MessageType> topics,
                                              transport::EventHandler handler,
                                              transport::ConnectionHandler on_connection) {
  const auto* ep = settings_.deployment.find(node);
  if (ep == nullptr)
    throw std::runtime_error("cannot subscribe to '" + node + "': not in the deployment");
  return subscribe(transport::Endpoint{ep->name, ep->host, ep->port}, std::move(topics),
                   std::move(handler), std::move(on_connection));
}

transport::Subscriber& NodeRuntime::subscribe(transport::Endpoint endpoint,
                                              std::vector<v1::MessageType> topics,
                                              transport::EventHandler handler,
                                              transport::ConnectionHandler on_connection) {
  auto sub =
      std::make_unique<transport::Subscriber>(executor_.context(), options_, std::move(endpoint),
                                              std::move(topics), *clock_, settings_.logger);
  sub->on_event(std::move(handler));
  if (on_connection) sub->on_connection(std::move(on_connection));
  sub->start();
  std::lock_guard lock(mu_);
  subscribers_.push_back(std::move(sub));
  return *subscribers_.back();
}

void NodeRuntime::start_clock_sync() {
  const auto* master = settings_.deployment.find(settings_.deployment.time_master);
  if (master == nullptr) return;  // load_deployment guarantees it exists
  time_sync_ = std::make_unique<transport::Subscriber>(
      executor_.context(), options_, transport::Endpoint{master->name, master->host, master->port},
      std::vector<v1::MessageType>{}, *clock_, settings_.logger);
  clock::ClockSyncSchedule schedule;
  const auto synced_interval = milliseconds(settings_.deployment.clock_sync.interval_ms);
  const auto fast_interval = milliseconds(schedule.interval_ns(false) / clock::kNanosPerMilli);
  time_sync_->on_time_sync([this, synced_interval, fast_interval](const v1::TimeSyncReply& r,
                                                                  clock::Nanos t4) {
    const auto verdict =
        estimator_->add_sample(clock::make_sample(r.t1_ns(), r.t2_ns(), r.t3_ns(), t4));
    if (verdict == clock::SampleVerdict::kMasterStep)
      settings_.logger->warn("time master's clock stepped by {:.1f} ms; clock sync restarted",
                             estimator_->stats().last_step_ms);
    const bool synced = estimator_->synced();
    bool changed = false;
    {
      std::lock_guard lock(mu_);
      changed = synced != was_synced_;
      was_synced_ = synced;
    }
    if (changed) {
      const auto est = estimator_->estimate();
      if (synced)
        settings_.logger->info(
            "clock synced to master '{}': offset {:.3f} ms, drift {:.1f} ppm, ±{:.3f} ms",
            settings_.deployment.time_master, est.offset_ns / 1e6, est.drift_ppm,
            est.uncertainty_ms);
      else
        settings_.logger->warn("clock sync to master '{}' lost", settings_.deployment.time_master);
      // Exchange often until synced, then at the configured pace.
      time_sync_->set_time_sync_interval(synced ? synced_interval : fast_interval);
    }
  });
  time_sync_->set_time_sync_interval(fast_interval);
  time_sync_->start();
}

clock::MasterStamp NodeRuntime::master_time(clock::Nanos local_ns) const {
  if (!estimator_) return clock::MasterStamp{local_ns, local_ns, 0.0, true};
  return estimator_->stamp(local_ns);
}

void NodeRuntime::stamp(v1::Header& header, v1::MessageType type, clock::Nanos local_capture_ns) {
  const auto t = master_time(local_capture_ns);
  header.set_node(settings_.node_name);
  {
    std::lock_guard lock(mu_);
    header.set_sequence(++sequence_[type]);
  }
  header.set_capture_time_ns(t.master_ns);
  header.set_local_capture_time_ns(local_capture_ns);
  header.set_time_uncertainty_ms(t.uncertainty_ms);
}

void NodeRuntime::set_cycle_time_ms(double ms) {
  std::lock_guard lock(mu_);
  cycle_time_ms_ = ms;
}

v1::NodeStatus NodeRuntime::status() const {
  v1::NodeStatus s;
  const auto now = clock_->now_ns();
  auto* h = s.mutable_header();
  h->set_node(settings_.node_name);
  const auto t = master_time(now);
  h->set_capture_time_ns(t.master_ns);
  h->set_local_capture_time_ns(now);
  h->set_time_uncertainty_ms(t.uncertainty_ms);
  {
    std::lock_guard lock(mu_);
    s.set_cycle_time_ms(cycle_time_ms_);
    if (publisher_) {
      const auto stats = publisher_->stats();
      s.set_events_published(stats.published);
      s.set_events_dropped(stats.dropped);
      for (const auto& p : stats.peers) {
        auto* ps = s.add_peers();
        ps->set_peer(p.node + "@" + p.address);
        ps->set_queue_depth(static_cast<std::uint32_t>(p.queue_frames));
        ps->set_dropped(p.dropped);
        ps->set_sent(p.sent);
      }
    }
  }
  if (estimator_) {
    const auto est = estimator_->estimate();
    s.set_clock_offset_ms(est.offset_ns_at(now) / 1e6);
    s.set_clock_uncertainty_ms(estimator_->uncertainty_ms_at(now));
    s.set_clock_drift_ppm(est.drift_ppm);
    s.set_clock_synced(estimator_->synced());
  } else {
    s.set_clock_synced(true);  // the master is the time base
  }
  s.set_uptime_s(static_cast<double>(now - start_ns_) / 1e9);
  return s;
}

void NodeRuntime::arm_status_timer() {  // on the timers' strand
  if (settings_.status_interval.count() <= 0) return;
  {
    std::lock_guard lock(mu_);
    if (shut_down_) return;  // shutdown() has cancelled (or is about to cancel) the timer
  }
  timers_->status.expires_after(settings_.status_interval);
  timers_->status.async_wait([this](boost::system::error_code ec) {
    if (ec) return;
    publish_status();
    arm_status_timer();
  });
}

void NodeRuntime::publish_status() {
  auto s = status();
  {
    std::lock_guard lock(mu_);
    s.mutable_header()->set_sequence(++sequence_[v1::NODE_STATUS]);
  }
  const auto published = s.events_published();
  const double secs = static_cast<double>(settings_.status_interval.count()) / 1000.0;
  settings_.logger->info(
      "status: {} peers, published {} ({:.0f}/s), dropped {}, cycle {:.1f} ms, clock {}",
      s.peers_size(), published, static_cast<double>(published - last_published_) / secs,
      s.events_dropped(), s.cycle_time_ms(),
      is_time_master() ? std::string("master")
      : s.clock_synced()
          ? fmt::format("{:+.3f} ms ±{:.3f}", s.clock_offset_ms(), s.clock_uncertainty_ms())
          : std::string("not synced"));
  last_published_ = published;
  bool have_publisher = false;
  {
    std::lock_guard lock(mu_);
    have_publisher = publisher_ != nullptr;
  }
  if (have_publisher) publisher_->publish(s);
}

void NodeRuntime::install_signal_handlers() {
  timers_->signals.add(SIGINT);
  timers_->signals.add(SIGTERM);
  timers_->signals.async_wait([this](boost::system::error_code ec, int signo) {
    if (ec) return;
    settings_.logger->info("{} received: stopping (a second signal exits at once)",
                           strsignal(signo));
    request_stop();
    timers_->signals.async_wait([this](boost::system::error_code ec2, int) {
      if (ec2) return;
      settings_.logger->warn("second signal: exiting without flushing");
      settings_.logger->flush();
      ::_exit(130);
    });
  });
}

void NodeRuntime::request_stop() {
  {
    std::lock_guard lock(mu_);
    stop_requested_ = true;
  }
  stop_cv_.notify_all();
}

bool NodeRuntime::stop_requested() const {
  std::lock_guard lock(mu_);
  return stop_requested_;
}

bool NodeRuntime::wait_for_stop(milliseconds timeout) {
  std::unique_lock lock(mu_);
  return stop_cv_.wait_for(lock, timeout, [this] { return stop_requested_; });
}

void NodeRuntime::wait_for_stop() {
  std::unique_lock lock(mu_);
  stop_cv_.wait(lock, [this] { return stop_requested_; });
}

void NodeRuntime::shutdown(milliseconds flush_timeout) {
  transport::Publisher* publisher = nullptr;  // publisher() may run on an I/O thread
  {
    std::lock_guard lock(mu_);
    if (shut_down_) return;
    shut_down_ = true;
    publisher = publisher_.get();
  }
  if (publisher && !publisher->wait_until_idle(flush_timeout))
    settings_.logger->warn("shutdown: some subscribers did not take all queued events within {} ms",
                           flush_timeout.count());
  asio::post(timers_->strand, [this] {
    boost::system::error_code ignored;
    timers_->status.cancel();
    timers_->signals.cancel(ignored);
  });
  std::vector<transport::Subscriber*> subscribers;  // subscribe() may run on an I/O thread
  {
    std::lock_guard lock(mu_);
    for (auto& s : subscribers_) subscribers.push_back(s.get());
  }
  for (auto* s : subscribers) s->stop();
  if (time_sync_) time_sync_->stop();
  if (publisher) publisher->stop();
  executor_.stop();
  settings_.logger->flush();
}

}  // namespace sigtrack::node

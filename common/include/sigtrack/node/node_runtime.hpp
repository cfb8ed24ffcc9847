#pragma once
// The runtime every sigtrack daemon is built on: logging with the node's name, its deployment
// (who listens where, the shared key), one publisher on its port, subscriptions to other nodes,
// clock sync with the time master, a periodic status message, and a clean stop on SIGINT/SIGTERM
// (flush, close, exit 0). Threads belong to the runtime's executor, never to the algorithm.

#include <spdlog/logger.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/clock/clock_sync.hpp"
#include "sigtrack/config/deployment.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/transport/executor.hpp"
#include "sigtrack/transport/publisher.hpp"
#include "sigtrack/transport/subscriber.hpp"

namespace sigtrack::node {

struct RuntimeSettings {
  std::string node_name;
  config::Deployment deployment;
  std::string key;
  std::shared_ptr<spdlog::logger> logger;
  clock::Clock* clock = nullptr;  // nullptr = SteadyClock
  int io_threads = 1;
  std::chrono::milliseconds status_interval{1000};
  // Listen here instead of the deployment's host:port (e.g. a second instance on one host).
  std::optional<std::pair<std::string, std::uint16_t>> listen_override;
};

// Transport options for `node` from a deployment: timing and queue bounds from its `transport`
// section, and as allowed peers every node the deployment names.
transport::TransportOptions transport_options(const config::Deployment& deployment,
                                              const std::string& node, const std::string& key);

class NodeRuntime {
 public:
  explicit NodeRuntime(RuntimeSettings settings);
  ~NodeRuntime();
  NodeRuntime(const NodeRuntime&) = delete;
  NodeRuntime& operator=(const NodeRuntime&) = delete;

  const std::string& name() const { return settings_.node_name; }
  spdlog::logger& log() { return *settings_.logger; }
  std::shared_ptr<spdlog::logger> logger() { return settings_.logger; }
  const config::Deployment& deployment() const { return settings_.deployment; }
  clock::Clock& clock() { return *clock_; }
  transport::Executor& executor() { return executor_; }
  const transport::TransportOptions& options() const { return options_; }

  // Starts the I/O threads, the status timer, and clock sync with the master (when not the master).
  void start();
  // The node's publisher, listening on its deployment port (created on first use).
  transport::Publisher& publisher();
  // Listens on the node's port now, before anything is published. A sensor node calls it at its
  // start: held until the scene or recording begins, it opened its port only with its first
  // event, and subscribers in reconnect back-off (up to reconnect_max_ms) then lost the first
  // seconds (demo: association took sound from 1.2 s, speaker from 5.8 s of the scene).
  void listen() { publisher(); }
  // Subscribes to `topics` of deployment node `node`; the handler runs on an I/O thread.
  // `on_connection` (optional) is installed before the subscription starts, so no connection
  // can be missed.
  transport::Subscriber& subscribe(const std::string& node, std::vector<v1::MessageType> topics,
                                   transport::EventHandler handler,
                                   transport::ConnectionHandler on_connection = {});
  transport::Subscriber& subscribe(transport::Endpoint endpoint,
                                   std::vector<v1::MessageType> topics,
                                   transport::EventHandler handler,
                                   transport::ConnectionHandler on_connection = {});

  // Time in the shared (master) base for a local monotonic time, with its uncertainty.
  clock::MasterStamp master_time(clock::Nanos local_ns) const;
  bool is_time_master() const { return settings_.node_name == settings_.deployment.time_master; }
  // Fills an event's header: node name, per-type sequence, capture times, uncertainty.
  void stamp(v1::Header& header, v1::MessageType type, clock::Nanos local_capture_ns);
  // stamp() and publish in one call.
  template <typename T>
  void publish_event(T& message, clock::Nanos local_capture_ns) {
    stamp(*message.mutable_header(), wire::message_type_v<T>, local_capture_ns);
    publisher().publish(message);
  }

  // Reported in the status message.
  void set_cycle_time_ms(double ms);

  // SIGINT/SIGTERM request a stop; a second signal exits at once.
  void install_signal_handlers();
  void request_stop();
  bool stop_requested() const;
  // Blocks until a stop is requested or `timeout` passes; true if stopped.
  bool wait_for_stop(std::chrono::milliseconds timeout);
  void wait_for_stop();
  // Flushes what publishers still hold (bounded), closes every connection, joins threads.
  void shutdown(std::chrono::milliseconds flush_timeout = std::chrono::milliseconds(1000));

  v1::NodeStatus status() const;

 private:
  void arm_status_timer();
  void publish_status();
  void start_clock_sync();

  RuntimeSettings settings_;
  clock::Clock* clock_;
  transport::TransportOptions options_;
  transport::Executor executor_;
  std::unique_ptr<transport::Publisher> publisher_;
  std::vector<std::unique_ptr<transport::Subscriber>> subscribers_;
  std::unique_ptr<transport::Subscriber> time_sync_;
  std::unique_ptr<clock::ClockSyncEstimator> estimator_;
  struct Timers;
  std::unique_ptr<Timers> timers_;

  mutable std::mutex mu_;
  std::condition_variable stop_cv_;
  bool stop_requested_ = false;
  bool started_ = false;
  bool shut_down_ = false;
  bool was_synced_ = false;
  std::map<int, std::uint64_t> sequence_;
  double cycle_time_ms_ = 0.0;
  clock::Nanos start_ns_ = 0;
  std::uint64_t last_published_ = 0;
};

}  // namespace sigtrack::node

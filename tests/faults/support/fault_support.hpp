#pragma once
// Shared by the fault tests (tests/faults/): awaiting conditions, shell commands, an in-process
// observer that hears the running nodes like sig-bag would, and paths of the bundled scene.

#include <spdlog/sinks/null_sink.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "sigtrack/config/deployment.hpp"
#include "sigtrack/node/node_runtime.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::faults {

using namespace std::chrono_literals;
using SteadyTime = std::chrono::steady_clock::time_point;

inline bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!cond()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);  // polling a condition, not a fixed wait
  }
  return true;
}

// `n` distinct loopback ports nobody listens on now: all bound at once, then released (binding one
// at a time can hand out the same port twice).
inline std::vector<std::uint16_t> free_ports(std::size_t n) {
  boost::asio::io_context io;
  std::vector<std::unique_ptr<boost::asio::ip::tcp::acceptor>> held;
  std::vector<std::uint16_t> ports;
  for (std::size_t i = 0; i < n; ++i) {
    held.push_back(std::make_unique<boost::asio::ip::tcp::acceptor>(
        io, boost::asio::ip::tcp::endpoint{boost::asio::ip::make_address("127.0.0.1"), 0}));
    ports.push_back(held.back()->local_endpoint().port());
  }
  return ports;
}

// Runs a shell command quietly; its exit status.
inline int sh(const std::string& command) {
  return std::system((command + " >/dev/null 2>&1").c_str());
}

inline std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

inline std::filesystem::path source_dir() {
  const char* env = std::getenv("SIGTRACK_SOURCE_DIR");
  return env != nullptr ? std::filesystem::path(env) : std::filesystem::path(SIGTRACK_SOURCE_DIR);
}
inline std::filesystem::path paper2_scene() {
  return source_dir() / "config/scenes/paper2-two-speakers.yaml";
}
inline std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// One event as the observer heard it: arrival time on the observer's clock and the message.
struct Heard {
  SteadyTime arrival;
  std::shared_ptr<google::protobuf::Message> message;
};

// A node of the deployment (e.g. "bag") run in-process: subscribes to `topics` of each named node
// and keeps every event with its arrival time.
class Observer {
 public:
  Observer(const config::Deployment& deployment, const std::string& name,
           std::optional<std::pair<std::string, std::uint16_t>> listen = std::nullopt) {
    node::RuntimeSettings s;
    s.node_name = name;
    s.deployment = deployment;
    s.key = config::load_shared_key(deployment.auth);
    s.logger =
        std::make_shared<spdlog::logger>(name, std::make_shared<spdlog::sinks::null_sink_mt>());
    s.listen_override = std::move(listen);
    rt_ = std::make_unique<node::NodeRuntime>(s);
  }
  ~Observer() { rt_->shutdown(); }

  void subscribe(const std::string& node, std::vector<v1::MessageType> topics) {
    rt_->subscribe(
        node, std::move(topics),
        [this, node](v1::MessageType type, const std::string&, const google::protobuf::Message& m) {
          std::shared_ptr<google::protobuf::Message> copy(m.New());
          copy->CopyFrom(m);
          std::lock_guard lock(mu_);
          heard_[{node, type}].push_back({std::chrono::steady_clock::now(), copy});
        });
  }
  void start() { rt_->start(); }
  node::NodeRuntime& runtime() { return *rt_; }

  std::vector<Heard> events(const std::string& node, v1::MessageType type) const {
    std::lock_guard lock(mu_);
    const auto it = heard_.find({node, type});
    return it == heard_.end() ? std::vector<Heard>{} : it->second;
  }
  std::size_t count(const std::string& node, v1::MessageType type) const {
    std::lock_guard lock(mu_);
    const auto it = heard_.find({node, type});
    return it == heard_.end() ? 0 : it->second.size();
  }
  // Events of `type` from `node` that arrived after `t`.
  std::size_t count_after(const std::string& node, v1::MessageType type, SteadyTime t) const {
    std::lock_guard lock(mu_);
    const auto it = heard_.find({node, type});
    if (it == heard_.end()) return 0;
    std::size_t n = 0;
    for (const auto& h : it->second) n += h.arrival > t ? 1 : 0;
    return n;
  }

 private:
  std::unique_ptr<node::NodeRuntime> rt_;
  mutable std::mutex mu_;
  std::map<std::pair<std::string, v1::MessageType>, std::vector<Heard>> heard_;
};

template <typename T>
const T& as(const Heard& h) {
  return static_cast<const T&>(*h.message);
}

// Largest gap between consecutive arrivals within [from, to] (and from `from` to the first one,
// and the last one to `to`), in ms.
inline double largest_gap_ms(const std::vector<Heard>& events, SteadyTime from, SteadyTime to) {
  SteadyTime last = from;
  double worst = 0;
  for (const auto& e : events) {
    if (e.arrival < from || e.arrival > to) continue;
    worst = std::max(worst, std::chrono::duration<double, std::milli>(e.arrival - last).count());
    last = e.arrival;
  }
  return std::max(worst, std::chrono::duration<double, std::milli>(to - last).count());
}

// Every pid of "<node>: started|restarted (pid N" lines in a sig-launch log, in order.
inline std::vector<int> launched_pids(const std::string& launch_log, const std::string& node) {
  std::vector<int> pids;
  const std::regex re(node + ": (?:started|restarted) \\(pid ([0-9]+)");
  for (std::sregex_iterator it(launch_log.begin(), launch_log.end(), re), end; it != end; ++it)
    pids.push_back(std::stoi((*it)[1]));
  return pids;
}

}  // namespace sigtrack::faults

#include "sigtrack/motor/command_gate.hpp"

#include <utility>

namespace sigtrack::motor {

CommandGate::CommandGate(std::string allowed_node, clock::Nanos log_interval_ns)
    : allowed_(std::move(allowed_node)), log_interval_ns_(log_interval_ns) {}

CommandGate::Decision CommandGate::check(const std::string& peer_node,
                                         const std::string& header_node, clock::Nanos now_ns) {
  Decision d;
  if (peer_node == allowed_ && header_node == allowed_) {
    ++accepted_;
    d.accept = true;
    return d;
  }
  ++refused_;
  d.sender = "peer '" + peer_node + "' (header node '" + header_node + "')";
  auto& s = senders_[peer_node + "\n" + header_node];
  ++s.unlogged;
  if (!s.logged || now_ns - s.last_log_ns >= log_interval_ns_) {
    d.log_now = true;
    d.refused_unlogged = s.unlogged;
    s.logged = true;
    s.last_log_ns = now_ns;
    s.unlogged = 0;
  }
  return d;
}

}  // namespace sigtrack::motor

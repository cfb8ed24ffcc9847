#pragma once
// Who may command the motor: only the node named in motor.command_from (DESIGN.md, "the motor
// node obeys only the configured attention node"). A command is accepted when it arrived on the
// subscription to that node AND its header names that node; anything else is refused, counted,
// and reported at most once per log interval per sender (a misbehaving peer cannot flood the log).

#include <cstdint>
#include <map>
#include <string>

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::motor {

class CommandGate {
 public:
  CommandGate(std::string allowed_node, clock::Nanos log_interval_ns);

  struct Decision {
    bool accept = false;
    bool log_now = false;                // refused and due to be logged
    std::uint64_t refused_unlogged = 0;  // refusals from this sender since its last log line
    std::string sender;                  // "peer 'face' (header node 'face')"
  };
  // `peer_node`: the authenticated publisher the command came from; `header_node`: what the
  // command's header says.
  Decision check(const std::string& peer_node, const std::string& header_node, clock::Nanos now_ns);

  const std::string& allowed_node() const { return allowed_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t refused() const { return refused_; }

 private:
  struct Sender {
    bool logged = false;
    clock::Nanos last_log_ns = 0;
    std::uint64_t unlogged = 0;
  };
  std::string allowed_;
  clock::Nanos log_interval_ns_;
  std::map<std::string, Sender> senders_;
  std::uint64_t accepted_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace sigtrack::motor

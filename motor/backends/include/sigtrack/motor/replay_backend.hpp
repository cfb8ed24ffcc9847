#pragma once
// The replay backend: the body yaw of a recording (MotorState events in a .siglog or .jsonl log,
// e.g. recorded by sig-bag) instead of a driven body, for regression replay of recorded sessions
// (issue 9, "replay"). Time runs from start_ns at the recording's first state; between two
// recorded states yaw and velocity are interpolated linearly; after the last one it stays there.

#include <vector>

#include "sigtrack/motor/backend.hpp"

namespace sigtrack::motor {

class ReplayBackend final : public MotorBackend {
 public:
  // Throws std::runtime_error naming the file if it cannot be read, is damaged or holds no state.
  ReplayBackend(const ReplayConfig& config, clock::Nanos start_ns);

  std::string describe() const override;
  bool drives() const override { return false; }
  MotorReading read(clock::Nanos now_ns) override;
  void write(const PwmCommand&) override {}
  void shutdown() noexcept override {}
  std::optional<ReplaySample> replay(clock::Nanos now_ns) override;

  std::size_t size() const { return samples_.size(); }

 private:
  std::string path_;
  std::vector<ReplaySample> samples_;  // by recorded time
  clock::Nanos start_ns_;
};

}  // namespace sigtrack::motor

#pragma once
// A driver for the association engine with injected time: the unit tests put events at exact
// times and positions (world = body while the body yaw is 0) and advance the engine's clock
// themselves.

#include <vector>

#include "builders.hpp"
#include "sigtrack/association/association_engine.hpp"

namespace sigtrack::association::testing {

// The engine with the body still at yaw 0 (motor states every 100 ms over the whole test).
class Driver {
 public:
  explicit Driver(AssociationSettings settings = {}, double motor_until_s = 30.0)
      : engine_(settings) {
    for (double t = 0.0; t <= motor_until_s + 1e-9; t += 0.1)
      engine_.add_motor_state(s_to_ns(t), 0.0);
  }
  AssociationEngine& engine() { return engine_; }
  void add(Observation o) { engine_.add(std::move(o)); }
  // Events every `period_s` from t0 to t1 (inclusive of t0, exclusive of t1).
  template <class Make>
  void every(double t0_s, double t1_s, double period_s, Make make) {
    for (int k = 0;; ++k) {
      const double t = t0_s + k * period_s;
      if (t >= t1_s - 1e-9) break;
      add(make(t));
    }
  }
  // Processes everything captured up to t_s (the clock at t_s + delay).
  void process_until(double t_s) {
    engine_.advance(s_to_ns(t_s) + engine_.intake().delay_ns(), snapshots_);
  }
  const std::vector<v1::StreamSnapshot>& snapshots() const { return snapshots_; }
  const v1::StreamSnapshot& last() const { return snapshots_.back(); }

 private:
  AssociationEngine engine_;
  std::vector<v1::StreamSnapshot> snapshots_;
};

// Streams of a snapshot by kind (ended ones left out unless asked).
inline std::vector<v1::Stream> of_kind(const v1::StreamSnapshot& s, v1::StreamKind kind,
                                       bool with_ended = false) {
  std::vector<v1::Stream> out;
  for (const auto& st : s.streams())
    if (st.kind() == kind && (with_ended || st.state() != v1::STREAM_ENDED)) out.push_back(st);
  return out;
}

}  // namespace sigtrack::association::testing

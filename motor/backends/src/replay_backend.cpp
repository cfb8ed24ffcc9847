#include "sigtrack/motor/replay_backend.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "sigtrack/eventlog/motor_log.hpp"

namespace sigtrack::motor {

ReplayBackend::ReplayBackend(const ReplayConfig& config, clock::Nanos start_ns)
    : path_(config.log.string()), start_ns_(start_ns) {
  // In capture-time order: the replay plays them at their recorded pace.
  for (const auto& m : eventlog::read_motor_states(path_, "motor replay: ")) {
    if (!config.node.empty() && m.header().node() != config.node) continue;
    if (m.mode() == v1::MOTOR_ERROR) continue;  // no believable yaw in it
    ReplaySample s;
    s.recorded_time_ns = m.header().capture_time_ns();
    s.yaw_deg = m.body_yaw_deg();
    s.velocity_deg_s = m.velocity_deg_s();
    s.pwm_duty = m.pwm_duty();
    s.target_yaw_deg = m.target_yaw_deg();
    samples_.push_back(s);
  }
  if (samples_.empty())
    throw std::runtime_error("motor replay: " + path_ + " holds no motor state" +
                             (config.node.empty() ? "" : " of node '" + config.node + "'"));
}

std::string ReplayBackend::describe() const {
  return fmt::format(
      "replay of {} ({} motor states, {:.1f} s)", path_, samples_.size(),
      static_cast<double>(samples_.back().recorded_time_ns - samples_.front().recorded_time_ns) /
          clock::kNanosPerSecond);
}

MotorReading ReplayBackend::read(clock::Nanos now_ns) {
  MotorReading r;
  r.time_ns = now_ns;
  r.error = "the replay backend has no potentiometer";
  return r;
}

std::optional<ReplaySample> ReplayBackend::replay(clock::Nanos now_ns) {
  const clock::Nanos t = samples_.front().recorded_time_ns + (now_ns - start_ns_);
  const auto b = std::upper_bound(
      samples_.begin(), samples_.end(), t,
      [](clock::Nanos time, const ReplaySample& s) { return time < s.recorded_time_ns; });
  if (b == samples_.begin()) return samples_.front();
  if (b == samples_.end()) {
    ReplaySample last = samples_.back();
    last.ended = t > last.recorded_time_ns;
    return last;
  }
  const auto a = b - 1;
  if (a->recorded_time_ns == t) return *a;
  const double f = static_cast<double>(t - a->recorded_time_ns) /
                   static_cast<double>(b->recorded_time_ns - a->recorded_time_ns);
  ReplaySample s = *a;
  s.recorded_time_ns = t;
  s.yaw_deg = a->yaw_deg + f * (b->yaw_deg - a->yaw_deg);
  s.velocity_deg_s = a->velocity_deg_s + f * (b->velocity_deg_s - a->velocity_deg_s);
  return s;
}

}  // namespace sigtrack::motor

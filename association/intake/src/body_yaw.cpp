#include "sigtrack/association/body_yaw.hpp"

#include <algorithm>
#include <cmath>

namespace sigtrack::association {
namespace {

double wrap_deg(double a) {
  double r = std::remainder(a, 360.0);
  if (r <= -180.0) r += 360.0;
  return r;
}

}  // namespace

void BodyYawEstimator::add(Nanos time_ns, double yaw_deg) {
  const auto it = std::lower_bound(states_.begin(), states_.end(), time_ns,
                                   [](const State& s, Nanos t) { return s.time_ns < t; });
  // Unwrap against a neighbour so that a turn through ±180° stays one straight line.
  double unwrapped = yaw_deg;
  if (it != states_.begin())
    unwrapped = std::prev(it)->yaw_deg + wrap_deg(yaw_deg - std::prev(it)->yaw_deg);
  else if (it != states_.end())
    unwrapped = it->yaw_deg + wrap_deg(yaw_deg - it->yaw_deg);
  if (it != states_.end() && it->time_ns == time_ns) {
    it->yaw_deg = unwrapped;
    return;
  }
  states_.insert(it, State{time_ns, unwrapped});
}

void BodyYawEstimator::forget_before(Nanos time_ns) {
  // Keep regression_states_each_side states before the cut: an event just after it still needs
  // them.
  const auto keep = static_cast<std::size_t>(std::max(1, settings_.regression_states_each_side));
  while (states_.size() > keep && states_[keep].time_ns < time_ns) states_.pop_front();
}

BodyYaw BodyYawEstimator::at(Nanos time_ns) const {
  BodyYaw out;
  if (states_.empty()) {
    out.flagged = true;
    return out;
  }
  const auto after = std::lower_bound(states_.begin(), states_.end(), time_ns,
                                      [](const State& s, Nanos t) { return s.time_ns < t; });
  if (after != states_.end() && after->time_ns == time_ns) {
    out.yaw_deg = wrap_deg(after->yaw_deg);
    out.bracketed = true;
    return out;
  }
  const auto k = static_cast<std::ptrdiff_t>(std::max(1, settings_.regression_states_each_side));
  const std::ptrdiff_t i_after = after - states_.begin();
  const auto n = static_cast<std::ptrdiff_t>(states_.size());
  const bool has_before = i_after > 0;
  const bool has_after = i_after < n;
  out.bracketed = has_before && has_after;
  std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i_after - k);
  std::ptrdiff_t hi = std::min(n, i_after + k);  // exclusive
  if (!has_after) {
    const Nanos gap = time_ns - states_.back().time_ns;
    if (static_cast<double>(gap) > settings_.max_extrapolation_ms * 1e6) {
      out.yaw_deg = wrap_deg(states_.back().yaw_deg);
      out.flagged = true;
      return out;
    }
  }
  if (!has_before) {  // before the first state: nothing to regress towards
    out.yaw_deg = wrap_deg(states_.front().yaw_deg);
    out.flagged = true;
    return out;
  }
  // Extrapolation needs a slope: the last two states at least.
  if (!has_after) lo = std::max<std::ptrdiff_t>(0, n - std::max<std::ptrdiff_t>(2, k));
  if (hi - lo < 2) {
    out.yaw_deg = wrap_deg(states_[static_cast<std::size_t>(lo)].yaw_deg);
    return out;
  }
  // Least squares yaw = a + b (t - t_event), times in seconds relative to the event.
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double m = static_cast<double>(hi - lo);
  for (std::ptrdiff_t i = lo; i < hi; ++i) {
    const auto& s = states_[static_cast<std::size_t>(i)];
    const double t = static_cast<double>(s.time_ns - time_ns) * 1e-9;
    st += t;
    sy += s.yaw_deg;
    stt += t * t;
    sty += t * s.yaw_deg;
  }
  const double den = m * stt - st * st;
  const double a = std::abs(den) < 1e-18 ? sy / m : (sy * stt - st * sty) / den;
  out.yaw_deg = wrap_deg(a);
  return out;
}

}  // namespace sigtrack::association

#include "sigtrack/clock/clock_sync.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sigtrack::clock {

namespace {

double to_double(Nanos v) { return static_cast<double>(v); }

struct Point {
  double x, y;
};

// > 0 when o -> a -> b turns counter-clockwise.
double cross(const Point& o, const Point& a, const Point& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Lower convex hull by Andrew's monotone chain; the points come sorted by x (and y).
std::vector<Point> lower_hull(const std::vector<Point>& sorted) {
  std::vector<Point> hull;
  for (const Point& p : sorted) {
    while (hull.size() >= 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0.0) hull.pop_back();
    hull.push_back(p);
  }
  return hull;
}

// min over points of (y - b x): the largest intercept of a line of slope b below every point.
double lowest_intercept(const std::vector<Point>& hull, double b) {
  double v = std::numeric_limits<double>::infinity();
  for (const Point& p : hull) v = std::min(v, p.y - b * p.x);
  return v;
}

// max over points of (y - b x): the smallest intercept of a line of slope b above every point.
double highest_intercept(const std::vector<Point>& hull, double b) {
  double v = -std::numeric_limits<double>::infinity();
  for (const Point& p : hull) v = std::max(v, p.y - b * p.x);
  return v;
}

void add_edge_slopes(const std::vector<Point>& hull, double limit, std::vector<double>& out) {
  for (std::size_t i = 1; i < hull.size(); ++i) {
    const double dx = hull[i].x - hull[i - 1].x;
    if (dx <= 0.0) continue;
    const double slope = (hull[i].y - hull[i - 1].y) / dx;
    if (slope > -limit && slope < limit) out.push_back(slope);
  }
}

// The line fitted to a window, in coordinates x = local - ref, y = offset - y0 (ns).
struct Solution {
  double a = 0.0, b = 0.0;  // the estimate line
  bool drift_estimated = false;
  double margin = 0.0;  // best achievable smallest slack over all slopes (< 0: inconsistent)
  std::vector<ClockEstimate::Vertex> feasible;  // offsets relative to y0
  std::size_t on_hull = 0;
};

template <typename Window>
Solution solve(const Window& window, Nanos ref, Nanos y0, const ClockSyncConfig& config) {
  // Requests give points the line must pass below, replies points it must pass above.
  std::vector<Point> below, above;
  below.reserve(window.size());
  above.reserve(window.size());
  Nanos first_mid = window.front().mid_ns, last_mid = first_mid;
  for (const auto& e : window) {
    const TimeSyncSample& s = e.sample;
    below.push_back(
        {to_double(s.t1_local_ns - ref), to_double((s.t2_master_ns - s.t1_local_ns) - y0)});
    above.push_back(
        {to_double(s.t4_local_ns - ref), to_double((s.t3_master_ns - s.t4_local_ns) - y0)});
    first_mid = std::min(first_mid, e.mid_ns);
    last_mid = std::max(last_mid, e.mid_ns);
  }
  const auto by_x = [](const Point& p, const Point& q) {
    return p.x < q.x || (p.x == q.x && p.y < q.y);
  };
  if (!std::is_sorted(below.begin(), below.end(), by_x))
    std::sort(below.begin(), below.end(), by_x);
  if (!std::is_sorted(above.begin(), above.end(), by_x))
    std::sort(above.begin(), above.end(), by_x);
  const std::vector<Point> upper_bound_hull = lower_hull(below);
  // Upper hull of `above` = lower hull of the points mirrored in y.
  for (Point& p : above) p.y = -p.y;
  std::vector<Point> lower_bound_hull = lower_hull(above);
  for (Point& p : lower_bound_hull) p.y = -p.y;

  // F(b) = the highest line of slope b under the request points, G(b) = the lowest line above the
  // reply points. H = F - G is concave and piecewise linear with corners at the hulls' edge slopes.
  const double limit = config.drift_limit_ppm * 1e-6;
  std::vector<double> slopes{-limit, limit};
  add_edge_slopes(upper_bound_hull, limit, slopes);
  add_edge_slopes(lower_bound_hull, limit, slopes);
  std::sort(slopes.begin(), slopes.end());
  slopes.erase(std::unique(slopes.begin(), slopes.end()), slopes.end());
  const auto F = [&](double b) { return lowest_intercept(upper_bound_hull, b); };
  const auto G = [&](double b) { return highest_intercept(lower_bound_hull, b); };
  std::vector<double> h(slopes.size());
  for (std::size_t i = 0; i < slopes.size(); ++i) h[i] = F(slopes[i]) - G(slopes[i]);

  // The largest margin; on a plateau, its middle (H is concave, so the plateau is contiguous).
  const double h_max = *std::max_element(h.begin(), h.end());
  const double relax = std::max(0.0, -0.5 * h_max);
  const auto fits = [&](std::size_t i) { return h[i] + 2.0 * relax >= 0.0; };
  constexpr double kPlateauNs = 0.5;
  std::size_t first = h.size(), last = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h[i] >= h_max - kPlateauNs && fits(i)) {
      first = std::min(first, i);
      last = i;
    }
  }
  const double b_best = 0.5 * (slopes[first] + slopes[last]);

  Solution sol;
  sol.margin = 0.5 * h_max;
  sol.on_hull = upper_bound_hull.size() + lower_bound_hull.size();
  sol.drift_estimated = last_mid - first_mid >= config.min_drift_span_ns;
  sol.b = sol.drift_estimated ? b_best : 0.0;
  sol.a = 0.5 * (F(sol.b) + G(sol.b));

  // The set of lines that fit (relaxed by the violation when none fits): slopes where
  // H + 2 relax >= 0, found by walking out from the best slope; its corners lie on F and G at
  // the corner slopes inside and at the two ends.
  const auto root = [&](std::size_t i, std::size_t j) {  // H + 2 relax = 0 between slopes i and j
    const double vi = h[i] + 2.0 * relax, vj = h[j] + 2.0 * relax;
    return vi == vj ? slopes[i] : slopes[i] + (slopes[j] - slopes[i]) * vi / (vi - vj);
  };
  std::size_t lo = first;
  while (lo > 0 && fits(lo - 1)) --lo;
  std::size_t hi = last;
  while (hi + 1 < slopes.size() && fits(hi + 1)) ++hi;
  std::vector<double> corners;
  corners.push_back(lo > 0 ? root(lo, lo - 1) : slopes[lo]);
  for (std::size_t i = lo; i <= hi; ++i) corners.push_back(slopes[i]);
  corners.push_back(hi + 1 < slopes.size() ? root(hi, hi + 1) : slopes[hi]);
  for (double b : corners) {
    sol.feasible.push_back({F(b) + relax, b});
    sol.feasible.push_back({G(b) - relax, b});
  }
  if (sol.drift_estimated) {
    // The estimate is the centroid of that set: with the delays' density flat near their minimum
    // (exponential queueing, or uniform), every line in it is about equally likely, and the mean
    // line minimises the squared error at every time. It averages over the slopes the data allows
    // instead of tilting to one corner (the largest-margin line did: ~2x the error after 10 s).
    // Shoelace formula over the polygon: the F chain left to right, then the G chain back.
    std::vector<Point> polygon;  // (rate, offset)
    for (double b : corners) polygon.push_back({b, F(b) + relax});
    for (auto it = corners.rbegin(); it != corners.rend(); ++it)
      polygon.push_back({*it, G(*it) - relax});
    const Point o = polygon.front();
    double area2 = 0.0, cb = 0.0, ca = 0.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point p{polygon[i].x - o.x, polygon[i].y - o.y};
      const Point& n0 = polygon[(i + 1) % polygon.size()];
      const Point q{n0.x - o.x, n0.y - o.y};
      const double c = p.x * q.y - q.x * p.y;
      area2 += c;
      cb += (p.x + q.x) * c;
      ca += (p.y + q.y) * c;
    }
    if (std::abs(area2) > 0.0 && std::isfinite(area2)) {
      const double b = o.x + cb / (3.0 * area2);
      const double a = o.y + ca / (3.0 * area2);
      if (std::isfinite(a) && std::isfinite(b)) {
        sol.b = b;
        sol.a = a;
      }
    }
  }
  return sol;
}

}  // namespace

double TimeSyncSample::offset_ns() const {
  // Sum the two integer differences first: exact in int64, one rounding in the conversion.
  return 0.5 * to_double((t2_master_ns - t1_local_ns) + (t3_master_ns - t4_local_ns));
}

double ClockEstimate::offset_ns_at(Nanos local_ns) const {
  if (!valid) return 0.0;
  return offset_ns + offset_rate * to_double(local_ns - reference_local_ns);
}

Nanos ClockEstimate::to_master(Nanos local_ns) const {
  if (!valid) return local_ns;
  return local_ns + std::llround(offset_ns_at(local_ns));
}

Nanos ClockEstimate::to_local(Nanos master_ns) const {
  if (!valid) return master_ns;
  // master = local + offset + rate * (local - ref), so
  // local - ref = (master - ref - offset) / (1 + rate).
  const double u = (to_double(master_ns - reference_local_ns) - offset_ns) / (1.0 + offset_rate);
  return reference_local_ns + std::llround(u);
}

double ClockEstimate::min_offset_ns_at(Nanos local_ns) const {
  const double x = to_double(local_ns - reference_local_ns);
  double v = std::numeric_limits<double>::infinity();
  for (const Vertex& c : feasible) v = std::min(v, c.offset_ns + c.rate * x);
  return v;
}

double ClockEstimate::max_offset_ns_at(Nanos local_ns) const {
  const double x = to_double(local_ns - reference_local_ns);
  double v = -std::numeric_limits<double>::infinity();
  for (const Vertex& c : feasible) v = std::max(v, c.offset_ns + c.rate * x);
  return v;
}

double ClockEstimate::uncertainty_ms_at(Nanos local_ns) const {
  if (!valid) return std::numeric_limits<double>::infinity();
  const double estimate = offset_ns_at(local_ns);
  const double spread =
      std::max(max_offset_ns_at(local_ns) - estimate, estimate - min_offset_ns_at(local_ns));
  const double residual = std::max(0.0, -margin_ns);
  const double age_ns = to_double(std::max<Nanos>(0, local_ns - newest_sample_local_ns));
  const double ns = std::max(0.0, spread) + residual + holdover_drift_ppm * 1e-6 * age_ns +
                    to_double(uncertainty_floor_ns);
  return ns / to_double(kNanosPerMilli);
}

ClockSyncEstimator::ClockSyncEstimator(const Clock& local_clock, ClockSyncConfig config)
    : local_clock_(local_clock), config_(config) {
  config_.window_samples = std::max<std::size_t>(config_.window_samples, 2);
  config_.step_confirm_samples = std::max<std::size_t>(config_.step_confirm_samples, 1);
  refit_locked();
}

SampleVerdict ClockSyncEstimator::add_sample(const TimeSyncSample& sample) {
  std::lock_guard lock(mutex_);
  ++stats_.samples_added;
  const Nanos delay = sample.delay_ns();
  if (sample.t4_local_ns < sample.t1_local_ns || sample.t3_master_ns < sample.t2_master_ns ||
      delay < 0 || delay > config_.max_round_trip_ns) {
    ++stats_.rejected_implausible;
    return SampleVerdict::kRejectedImplausible;
  }
  const Entry entry{sample, sample.midpoint_local_ns()};

  // Step check: the request bounds the offset from above at t1, the reply from below at t4. If
  // every line that fits the window is beyond one of those bounds by more than the threshold, the
  // sample and the window cannot both be right.
  if (estimate_.valid && window_.size() >= 3) {
    const double upper = to_double(sample.t2_master_ns - sample.t1_local_ns);
    const double lower = to_double(sample.t3_master_ns - sample.t4_local_ns);
    const double threshold = to_double(config_.step_threshold_ns);
    const double below_by = estimate_.min_offset_ns_at(sample.t1_local_ns) - upper;
    const double above_by = lower - estimate_.max_offset_ns_at(sample.t4_local_ns);
    if (below_by > threshold || above_by > threshold) {
      held_back_.push_back(entry);
      if (held_back_.size() >= config_.step_confirm_samples) {
        // A step only if the held-back samples agree with each other: all on the same side of
        // the window's lines and their offset intervals overlapping (within the threshold).
        bool same_side = true;
        double lo = -std::numeric_limits<double>::infinity();
        double hi = std::numeric_limits<double>::infinity();
        for (const Entry& e : held_back_) {
          const double off = e.sample.offset_ns();
          const double half = 0.5 * to_double(e.sample.delay_ns());
          same_side = same_side && ((off > estimate_.offset_ns_at(e.mid_ns)) == (above_by > 0.0));
          lo = std::max(lo, off - half);
          hi = std::min(hi, off + half);
        }
        if (same_side && lo <= hi + threshold) {
          ++stats_.master_steps;
          stats_.last_step_local_ns = entry.mid_ns;
          stats_.last_step_ms = (sample.offset_ns() - estimate_.offset_ns_at(entry.mid_ns)) / 1e6;
          stats_.samples_accepted += held_back_.size();
          window_.assign(held_back_.begin(), held_back_.end());
          held_back_.clear();
          synced_ = false;
          refit_locked();
          return SampleVerdict::kMasterStep;
        }
        // They disagree: the oldest was a lone outlier.
        held_back_.erase(held_back_.begin());
        ++stats_.rejected_outliers;
      }
      return SampleVerdict::kHeldBack;
    }
  }
  stats_.rejected_outliers += held_back_.size();
  held_back_.clear();

  window_.push_back(entry);
  ++stats_.samples_accepted;
  while (window_.size() > config_.window_samples) window_.pop_front();
  Nanos newest = window_.front().mid_ns;
  for (const Entry& e : window_) newest = std::max(newest, e.mid_ns);
  std::erase_if(window_, [&](const Entry& e) { return e.mid_ns < newest - config_.window_ns; });
  refit_locked();
  return SampleVerdict::kAccepted;
}

void ClockSyncEstimator::reset() {
  std::lock_guard lock(mutex_);
  window_.clear();
  held_back_.clear();
  synced_ = false;
  refit_locked();
}

void ClockSyncEstimator::refit_locked() {
  ClockEstimate est;
  est.holdover_drift_ppm = config_.holdover_drift_ppm;
  est.uncertainty_floor_ns = config_.uncertainty_floor_ns;
  if (window_.empty()) {
    estimate_ = est;
    return;
  }
  // Anchor at the newest sample (where the estimate is used) and subtract its offset so the hull
  // arithmetic stays in small numbers.
  const auto newest_of = [&] {
    const Entry* newest = &window_.front();
    for (const Entry& e : window_) {
      if (e.mid_ns > newest->mid_ns) newest = &e;
    }
    return newest;
  };
  const Entry* newest = newest_of();
  const Nanos ref = newest->mid_ns;
  const Nanos y0 = newest->sample.t2_master_ns - newest->sample.t1_local_ns;
  Solution sol = solve(window_, ref, y0, config_);
  const double tolerance = to_double(config_.consistency_tolerance_ns);
  if (sol.margin < -tolerance && window_.size() > 2) {
    // No line fits the window: the rate changed (a clock was slewed) within it. Dropping old
    // samples can only widen the set of lines that fit, so binary-search the longest suffix that
    // fits; then keep only its newer half: at the edge of consistency a line just fits across the
    // change, and its squeezed feasible set would claim an accuracy the bent data does not have.
    const auto suffix_margin = [&](std::size_t start) {
      const std::deque<Entry> tail(window_.begin() + static_cast<std::ptrdiff_t>(start),
                                   window_.end());
      return solve(tail, ref, y0, config_).margin;
    };
    std::size_t bad = 0, good = window_.size() - 2;  // the last two samples always fit a line
    while (good - bad > 1) {
      const std::size_t mid = bad + (good - bad) / 2;
      (suffix_margin(mid) < -tolerance ? bad : good) = mid;
    }
    const std::size_t keep = std::max<std::size_t>(2, (window_.size() - good) / 2);
    const std::size_t drop = window_.size() - keep;
    window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(drop));
    stats_.inconsistent_drops += drop;
    sol = solve(window_, ref, y0, config_);
  }

  Nanos min_delay = window_.front().sample.delay_ns();
  for (const Entry& e : window_) min_delay = std::min(min_delay, e.sample.delay_ns());
  est.valid = true;
  est.drift_estimated = sol.drift_estimated;
  est.reference_local_ns = ref;
  est.offset_ns = to_double(y0) + sol.a;
  est.offset_rate = sol.b;
  // offset = master - local, so d(master)/d(local) = 1 + rate and the local clock's rate against
  // the master is 1 / (1 + rate).
  est.drift_ppm = -sol.b / (1.0 + sol.b) * 1e6;
  est.newest_sample_local_ns = ref;
  est.samples_in_window = window_.size();
  est.samples_on_hull = sol.on_hull;
  est.min_delay_ns = min_delay;
  est.margin_ns = sol.margin;
  est.feasible.reserve(sol.feasible.size());
  for (const auto& v : sol.feasible) est.feasible.push_back({to_double(y0) + v.offset_ns, v.rate});
  est.uncertainty_ms = est.uncertainty_ms_at(ref);
  estimate_ = std::move(est);
}

ClockEstimate ClockSyncEstimator::estimate() const {
  std::lock_guard lock(mutex_);
  return estimate_;
}

Nanos ClockSyncEstimator::to_master(Nanos local_ns) const {
  std::lock_guard lock(mutex_);
  return estimate_.to_master(local_ns);
}

Nanos ClockSyncEstimator::to_local(Nanos master_ns) const {
  std::lock_guard lock(mutex_);
  return estimate_.to_local(master_ns);
}

double ClockSyncEstimator::uncertainty_ms() const {
  return uncertainty_ms_at(local_clock_.now_ns());
}

double ClockSyncEstimator::uncertainty_ms_at(Nanos local_ns) const {
  std::lock_guard lock(mutex_);
  return estimate_.uncertainty_ms_at(local_ns);
}

bool ClockSyncEstimator::synced_locked(Nanos now_ns) const {
  if (!estimate_.valid) {
    synced_ = false;
  } else {
    // Half the smallest round trip is what no estimator can go below (one-way delays are not
    // observable): over a link of tens of ms the bars are that much higher, or such a node would
    // never call itself synced and keep exchanging at the fast rate.
    const double link_floor_ms = 0.5 * static_cast<double>(estimate_.min_delay_ns) / 1e6;
    const double uncertainty = estimate_.uncertainty_ms_at(now_ns) - link_floor_ms;
    if (synced_) {
      synced_ = uncertainty <= config_.lost_sync_uncertainty_ms;
    } else {
      synced_ = estimate_.samples_in_window >= config_.min_samples_for_sync &&
                uncertainty <= config_.synced_uncertainty_ms;
    }
  }
  return synced_;
}

bool ClockSyncEstimator::synced() const {
  const Nanos now = local_clock_.now_ns();
  std::lock_guard lock(mutex_);
  return synced_locked(now);
}

MasterStamp ClockSyncEstimator::stamp(Nanos local_ns) const {
  const Nanos now = local_clock_.now_ns();
  std::lock_guard lock(mutex_);
  return MasterStamp{estimate_.to_master(local_ns), local_ns, estimate_.uncertainty_ms_at(local_ns),
                     synced_locked(now)};
}

ClockSyncStats ClockSyncEstimator::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace sigtrack::clock

#include "sigtrack/association/stream.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sigtrack::association {

double wrap_azimuth_deg(double a) {
  double r = std::remainder(a, 360.0);
  if (r <= -180.0) r += 360.0;
  return r;
}

double azimuth_distance_deg(double a, double b) { return std::abs(wrap_azimuth_deg(a - b)); }

double floor_distance_m(const Position& a, const Position& b) {
  if (!a.located() || !b.located() || !a.has_distance() || !b.has_distance()) return kNaN;
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  const double ax = a.distance_m * std::cos(a.azimuth_deg * kDegToRad);
  const double ay = a.distance_m * std::sin(a.azimuth_deg * kDegToRad);
  const double bx = b.distance_m * std::cos(b.azimuth_deg * kDegToRad);
  const double by = b.distance_m * std::sin(b.azimuth_deg * kDegToRad);
  return std::hypot(ax - bx, ay - by);
}

bool within_face_gate(const Position& a, const Position& b, double gate_m,
                      double range_tolerance_rel) {
  if (!a.located() || !b.located() || !a.has_distance() || !b.has_distance()) return false;
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  const double mean_r = 0.5 * (a.distance_m + b.distance_m);
  const double across = mean_r * azimuth_distance_deg(a.azimuth_deg, b.azimuth_deg) * kDegToRad;
  const double along = std::abs(a.distance_m - b.distance_m);
  return across <= gate_m && along <= gate_m + range_tolerance_rel * mean_r;
}

double candidate_world_deg(double theta_deg, double yaw_deg, bool behind) {
  // The direction behind the ears that sounds like θ in front: mirrored about the interaural axis.
  const double mirrored_deg = (theta_deg >= 0.0 ? 180.0 : -180.0) - theta_deg;
  return yaw_deg + (behind ? mirrored_deg : theta_deg);
}

namespace {
// Of a sound heard at body azimuth θ with the body at ψ, the world candidate (θ in front, or its
// mirror behind; wrapped) nearer `track_deg`.
double nearer_candidate_deg(double theta_deg, double yaw_deg, double track_deg) {
  const double front = wrap_azimuth_deg(candidate_world_deg(theta_deg, yaw_deg, false));
  const double back = wrap_azimuth_deg(candidate_world_deg(theta_deg, yaw_deg, true));
  return azimuth_distance_deg(back, track_deg) < azimuth_distance_deg(front, track_deg) ? back
                                                                                        : front;
}

bool is_behind(double body_azimuth_deg) {
  return std::abs(wrap_azimuth_deg(body_azimuth_deg)) > 90.0;
}

int confirm_events(Modality m, const FormationSettings& s) {
  switch (m) {
    case Modality::kSound:
      return s.sound_confirm_events;
    case Modality::kFace:
      return s.face_confirm_events;
    case Modality::kSpeaker:
      return s.speaker_confirm_events;
    case Modality::kStereo:
      return s.stereo_confirm_events;
  }
  return 1;
}
}  // namespace

Stream::Stream(std::uint64_t key, std::uint64_t id, const Observation& first,
               const FormationSettings& settings)
    : settings_(&settings),
      key_(key),
      id_(id),
      modality_(first.modality),
      start_ns_(first.time_ns),
      last_event_ns_(first.time_ns) {
  side_resolved_ = modality_ != Modality::kSound || !settings.resolve_front_back;
  add(first);
}

void Stream::add(const Observation& o) {
  ++events_;
  last_event_ns_ = std::max(last_event_ns_, o.time_ns);
  yaw_flagged_ = o.yaw_flagged;
  if (events_ >= static_cast<std::uint64_t>(std::max(1, confirm_events(modality_, *settings_))))
    confirmed_ = true;
  if (o.f0_hz > 0.0) {
    // The latest F0 with a little memory: a voice's pitch drifts; an event joined by a harmonic
    // relation (an octave error) leaves the stream's F0 as it is.
    const double r = f0_hz_ > 0.0 ? o.f0_hz / f0_hz_ : 1.0;
    if (std::abs(r - 1.0) <= settings_->harmonic_tolerance)
      f0_hz_ = f0_hz_ > 0.0 ? 0.5 * (f0_hz_ + o.f0_hz) : o.f0_hz;
  }
  if (!o.labels.empty()) vote(o.labels, o.time_ns);
  if (o.located()) {
    double az = world_azimuth_for(o);
    if (modality_ == Modality::kSound) behind_ = is_behind(az - o.body_yaw_deg);
    if (!points_.empty())
      az = points_.back().azimuth_deg + wrap_azimuth_deg(az - points_.back().azimuth_deg);
    points_.push_back(
        Point{o.time_ns, az, o.distance_m, o.elevation_deg, o.body_azimuth_deg, o.body_yaw_deg});
    const Nanos keep_from = last_event_ns_ - ms_to_ns(settings_->position_fit_ms);
    while (points_.size() > 1 && points_.front().t_ns < keep_from) points_.pop_front();
    refit();
    if (modality_ == Modality::kSound && settings_->resolve_front_back) {
      sides_.push_back(SidePoint{o.time_ns, o.body_azimuth_deg, o.body_yaw_deg});
      const Nanos side_from = last_event_ns_ - ms_to_ns(settings_->front_back_window_ms);
      while (sides_.size() > 1 && sides_.front().t_ns < side_from) sides_.pop_front();
      resolve_front_back();
    }
  }
}

void Stream::absorb(const Stream& other) {
  events_ += other.events_;
  start_ns_ = std::min(start_ns_, other.start_ns_);
  last_event_ns_ = std::max(last_event_ns_, other.last_event_ns_);
  if (events_ >= static_cast<std::uint64_t>(std::max(1, confirm_events(modality_, *settings_))))
    confirmed_ = true;
  for (const auto& [name, votes] : other.votes_) add_votes(name, votes);
  if (other.points_.empty()) return;
  const bool sides = modality_ == Modality::kSound && settings_->resolve_front_back;
  std::vector<Point> merged(points_.begin(), points_.end());
  for (Point p : other.points_) {
    // A sound on this stream's side: the candidate nearer its track (as add() places an event).
    if (sides && !points_.empty())
      p.azimuth_deg = nearer_candidate_deg(p.body_azimuth_deg, p.body_yaw_deg, track_at(p.t_ns));
    merged.push_back(p);
  }
  std::stable_sort(merged.begin(), merged.end(),
                   [](const Point& a, const Point& b) { return a.t_ns < b.t_ns; });
  for (std::size_t i = 1; i < merged.size(); ++i)
    merged[i].azimuth_deg = merged[i - 1].azimuth_deg +
                            wrap_azimuth_deg(merged[i].azimuth_deg - merged[i - 1].azimuth_deg);
  const Nanos keep_from = last_event_ns_ - ms_to_ns(settings_->position_fit_ms);
  points_.clear();
  for (const auto& p : merged)
    if (p.t_ns >= keep_from || &p == &merged.back()) points_.push_back(p);
  refit();
  if (sides) {
    std::vector<SidePoint> all(sides_.begin(), sides_.end());
    all.insert(all.end(), other.sides_.begin(), other.sides_.end());
    std::stable_sort(all.begin(), all.end(),
                     [](const SidePoint& a, const SidePoint& b) { return a.t_ns < b.t_ns; });
    const Nanos side_from = last_event_ns_ - ms_to_ns(settings_->front_back_window_ms);
    sides_.clear();
    for (const auto& p : all)
      if (p.t_ns >= side_from) sides_.push_back(p);
    resolve_front_back();
  }
}

double Stream::world_azimuth_for(const Observation& o) const {
  if (modality_ != Modality::kSound || !settings_->resolve_front_back || !o.located())
    return o.azimuth_deg;
  if (points_.empty())
    return wrap_azimuth_deg(candidate_world_deg(o.body_azimuth_deg, o.body_yaw_deg, behind_));
  return nearer_candidate_deg(o.body_azimuth_deg, o.body_yaw_deg, track_at(o.time_ns));
}

double Stream::track_at(Nanos t_ns) const {
  // The track the stream follows over the front-back window; without one yet, its line.
  return side_line_.valid() ? side_line_.at(t_ns) : position_at(t_ns).azimuth_deg;
}

namespace {
// The cost of a world track under a walker model: w(t) = a + b·t, the residuals with the sound's
// direction sd, the walker's angular speed b with a zero-mean prior of sd `speed_sd` (a MAP
// line fit; the cost is −2 log of its likelihood up to a constant common to both sides).
double walker_track_cost(const std::vector<double>& t_s, const std::vector<double>& w_deg,
                         double direction_sd_deg, double speed_sd_deg_s) {
  const double n = static_cast<double>(t_s.size());
  double mt = 0, mw = 0;
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    mt += t_s[k];
    mw += w_deg[k];
  }
  mt /= n;
  mw /= n;
  double stt = 0, stw = 0, sww = 0;
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    const double dt = t_s[k] - mt, dw = w_deg[k] - mw;
    stt += dt * dt;
    stw += dt * dw;
    sww += dw * dw;
  }
  const double var = direction_sd_deg * direction_sd_deg;
  const double b = stw / (stt + var / (speed_sd_deg_s * speed_sd_deg_s));
  const double rss = sww - 2.0 * b * stw + b * b * stt;
  return rss / var + b * b / (speed_sd_deg_s * speed_sd_deg_s);
}
}  // namespace

Stream::SideFit Stream::fit_picks(std::vector<char> pick) const {
  // The walker's MAP line through the picked candidates (see walker_track_cost), unwrapped
  // against the previous point; times in seconds from the last point.
  SideFit fit;
  fit.pick = std::move(pick);
  std::vector<double> t_s, w;
  t_s.reserve(sides_.size());
  w.reserve(sides_.size());
  for (std::size_t k = 0; k < sides_.size(); ++k) {
    const auto& p = sides_[k];
    const double c = candidate_world_deg(p.body_azimuth_deg, p.body_yaw_deg, fit.pick[k] != 0);
    t_s.push_back(static_cast<double>(p.t_ns - sides_.back().t_ns) * 1e-9);
    w.push_back(w.empty() ? c : w.back() + wrap_azimuth_deg(c - w.back()));
  }
  const double sd = settings_->front_back_direction_sd_deg;
  const double speed_sd = settings_->front_back_walker_speed_sd_deg_s;
  fit.cost = walker_track_cost(t_s, w, sd, speed_sd);
  double mt = 0, mw = 0, stt = 0, stw = 0;
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    mt += t_s[k];
    mw += w[k];
  }
  mt /= static_cast<double>(t_s.size());
  mw /= static_cast<double>(t_s.size());
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    stt += (t_s[k] - mt) * (t_s[k] - mt);
    stw += (t_s[k] - mt) * (w[k] - mw);
  }
  fit.line.t0_ns = sides_.back().t_ns;
  fit.line.slope_deg_s = stw / (stt + sd * sd / (speed_sd * speed_sd));
  fit.line.a_deg = mw - fit.line.slope_deg_s * mt;
  return fit;
}

Stream::SideFit Stream::refine(SideFit fit) const {
  // Each event on the candidate nearer the line, the line again through them, until it settles
  // (a few rounds: the two candidates of an event are far apart except near the side line).
  constexpr int kRounds = 4;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<char> pick(sides_.size());
    for (std::size_t k = 0; k < sides_.size(); ++k) {
      const auto& p = sides_[k];
      const double l = fit.line.at(p.t_ns);
      const double front = candidate_world_deg(p.body_azimuth_deg, p.body_yaw_deg, false);
      const double back = candidate_world_deg(p.body_azimuth_deg, p.body_yaw_deg, true);
      pick[k] = azimuth_distance_deg(back, l) < azimuth_distance_deg(front, l) ? 1 : 0;
    }
    if (pick == fit.pick) break;
    fit = fit_picks(std::move(pick));
  }
  return fit;
}

void Stream::resolve_front_back() {
  // Two tracks explain the same (θ, ψ): the source in front at ψ + θ, or behind at ψ ± 180° − θ.
  // For a still source the wrong one moves at twice the turn's speed (in front θ = φ − ψ, so its
  // mirror's world track is 2ψ − φ ± 180°); for a walker it bends wherever the turn does. The
  // track a walker explains better — little speed, a straight line — wins, by a margin.
  // A track is a line in world azimuth with each event on its nearer candidate, so a source that
  // the turn carries across the side line (±90°, where the candidates meet) stays on one track:
  // its events change sides there, the track does not.
  if (sides_.size() < 3) {
    side_line_ = Line{};
    return;
  }
  // The hypothesis the stream follows, carried on from the last event (or from its side).
  SideFit current = side_line_.valid()
                        ? refine(SideFit{side_line_, 0.0, {}})
                        : refine(fit_picks(std::vector<char>(sides_.size(), behind_ ? 1 : 0)));
  side_line_ = current.line;
  double yaw_lo = sides_.front().body_yaw_deg, yaw_hi = yaw_lo;
  for (const auto& p : sides_) {
    yaw_lo = std::min(yaw_lo, p.body_yaw_deg);
    yaw_hi = std::max(yaw_hi, p.body_yaw_deg);
  }
  if (yaw_hi - yaw_lo < settings_->front_back_min_yaw_span_deg) return;
  // The other hypotheses, each settled from its own start: every event on its other candidate;
  // all in front; all behind (the nearer-candidate rounds may carry one start into the current
  // track's basin; another start then still finds the other track). The best one that differs.
  std::vector<char> other(current.pick.size());
  for (std::size_t k = 0; k < other.size(); ++k) other[k] = current.pick[k] ? 0 : 1;
  SideFit alternative;
  bool found = false;
  for (auto start : {std::move(other), std::vector<char>(sides_.size(), 0),
                     std::vector<char>(sides_.size(), 1)}) {
    SideFit f = refine(fit_picks(std::move(start)));
    if (f.pick == current.pick || (found && f.cost >= alternative.cost)) continue;
    alternative = std::move(f);
    found = true;
  }
  if (!found) return;
  const bool ends_behind = alternative.pick.back() != 0;
  if (alternative.cost + settings_->front_back_decision_margin < current.cost &&
      !(ends_behind && seen_in_front_)) {
    adopt(alternative);
    side_resolved_ = true;
  } else if (current.cost + settings_->front_back_decision_margin < alternative.cost) {
    side_resolved_ = true;
  }
}

void Stream::adopt(const SideFit& fit) {
  side_line_ = fit.line;
  // Re-place the kept points on the candidates nearer the adopted track and fit the line again.
  for (std::size_t i = 0; i < points_.size(); ++i) {
    auto& p = points_[i];
    double az = nearer_candidate_deg(p.body_azimuth_deg, p.body_yaw_deg, side_line_.at(p.t_ns));
    if (i > 0) az = points_[i - 1].azimuth_deg + wrap_azimuth_deg(az - points_[i - 1].azimuth_deg);
    p.azimuth_deg = az;
  }
  behind_ = fit.pick.back() != 0;
  refit();
}

void Stream::set_seen_in_front(bool seen) {
  seen_in_front_ = seen;
  if (seen) side_resolved_ = true;
  if (seen && behind_ && settings_->resolve_front_back) move_to_side(false);
}

void Stream::start_behind() {
  if (modality_ == Modality::kSound && settings_->resolve_front_back && !seen_in_front_ && !behind_)
    move_to_side(true);
}

void Stream::move_to_side(bool behind) {
  // Re-place the kept points on the other candidate and fit the line again; the front-back test
  // starts again from this side.
  for (std::size_t i = 0; i < points_.size(); ++i) {
    auto& p = points_[i];
    double az = wrap_azimuth_deg(candidate_world_deg(p.body_azimuth_deg, p.body_yaw_deg, behind));
    if (i > 0) az = points_[i - 1].azimuth_deg + wrap_azimuth_deg(az - points_[i - 1].azimuth_deg);
    p.azimuth_deg = az;
  }
  behind_ = behind;
  side_line_ = Line{};
  refit();
}

void Stream::refit() {
  // Least squares lines through the kept points (times in seconds from the last point).
  fit_t0_ = points_.back().t_ns;
  double n = 0, st = 0, stt = 0, sa = 0, sta = 0;
  double nd = 0, std_ = 0, sttd = 0, sd = 0, stdd = 0;
  double ne = 0, se = 0;
  for (const auto& p : points_) {
    const double t = static_cast<double>(p.t_ns - fit_t0_) * 1e-9;
    n += 1;
    st += t;
    stt += t * t;
    sa += p.azimuth_deg;
    sta += t * p.azimuth_deg;
    if (!std::isnan(p.distance_m)) {
      nd += 1;
      std_ += t;
      sttd += t * t;
      sd += p.distance_m;
      stdd += t * p.distance_m;
    }
    if (!std::isnan(p.elevation_deg)) {
      ne += 1;
      se += p.elevation_deg;
    }
  }
  const bool sloped = static_cast<double>(points_.back().t_ns - points_.front().t_ns) >=
                      settings_->min_slope_span_ms * 1e6;
  // A sound's line (either side) is a walker's track: its slope has the walker's speed prior, a
  // MAP fit (FormationSettings::sound_slope_prior): slope = Sxy / (Sxx + (sd / speed_sd)^2).
  double ridge = 0.0;
  if (modality_ == Modality::kSound && settings_->sound_slope_prior &&
      settings_->front_back_walker_speed_sd_deg_s > 0.0) {
    const double r =
        settings_->front_back_direction_sd_deg / settings_->front_back_walker_speed_sd_deg_s;
    ridge = r * r;
  }
  auto line = [sloped, ridge](double cnt, double sx, double sxx, double sy, double sxy, double& v0,
                              double& slope) {
    const double den = cnt * sxx - sx * sx;
    // A span too short for a slope (one point, or all at one time): the mean.
    if (!sloped || cnt < 2 || den < 1e-6 * cnt * cnt) {
      v0 = sy / cnt;
      slope = 0.0;
      return;
    }
    slope = (cnt * sxy - sx * sy) / (den + cnt * ridge);  // den = cnt · Sxx
    v0 = (sy - slope * sx) / cnt;
  };
  line(n, st, stt, sa, sta, az0_, az_slope_);
  if (modality_ == Modality::kSound && settings_->resolve_front_back) {
    // The same line with every kept point on the other side (see other_side_position_at).
    double so = 0, sto = 0, prev = 0;
    bool first = true;
    for (const auto& p : points_) {
      // Each point's other candidate (points may sit on different sides: a crossing).
      const double front = candidate_world_deg(p.body_azimuth_deg, p.body_yaw_deg, false);
      const double back = candidate_world_deg(p.body_azimuth_deg, p.body_yaw_deg, true);
      double az =
          azimuth_distance_deg(front, p.azimuth_deg) <= azimuth_distance_deg(back, p.azimuth_deg)
              ? back
              : front;
      if (!first) az = prev + wrap_azimuth_deg(az - prev);
      first = false;
      prev = az;
      const double t = static_cast<double>(p.t_ns - fit_t0_) * 1e-9;
      so += az;
      sto += t * az;
    }
    line(n, st, stt, so, sto, other_az0_, other_az_slope_);
  }
  if (nd > 0)
    line(nd, std_, sttd, sd, stdd, dist0_, dist_slope_);
  else
    dist0_ = kNaN;
  elev_ = ne > 0 ? se / ne : kNaN;
}

Position Stream::position_at(Nanos t_ns) const {
  Position p;
  if (points_.empty()) return p;
  // Follow the line from the first kept point to max_extrapolation_ms past the last one.
  const Nanos lo = points_.front().t_ns;
  const Nanos hi = fit_t0_ + ms_to_ns(settings_->max_extrapolation_ms);
  const double t = static_cast<double>(std::clamp(t_ns, lo, hi) - fit_t0_) * 1e-9;
  p.azimuth_deg = wrap_azimuth_deg(az0_ + az_slope_ * t);
  if (!std::isnan(dist0_)) p.distance_m = std::max(0.0, dist0_ + dist_slope_ * t);
  p.elevation_deg = elev_;
  return p;
}

Position Stream::other_side_position_at(Nanos t_ns) const {
  Position p;
  if (points_.empty() || std::isnan(other_az0_)) return p;
  const Nanos lo = points_.front().t_ns;
  const Nanos hi = fit_t0_ + ms_to_ns(settings_->max_extrapolation_ms);
  const double t = static_cast<double>(std::clamp(t_ns, lo, hi) - fit_t0_) * 1e-9;
  p.azimuth_deg = wrap_azimuth_deg(other_az0_ + other_az_slope_ * t);
  return p;
}

double Stream::sound_azimuth_mismatch_deg(const Observation& o) const {
  const double predicted = position_at(o.time_ns).azimuth_deg;
  if (modality_ != Modality::kSound || !settings_->resolve_front_back || !o.located() ||
      points_.empty())
    return azimuth_distance_deg(predicted, world_azimuth_for(o));
  const double front = candidate_world_deg(o.body_azimuth_deg, o.body_yaw_deg, false);
  const double back = candidate_world_deg(o.body_azimuth_deg, o.body_yaw_deg, true);
  // Here: the nearer candidate (as world_azimuth_for picks it); there: either on the other line.
  double d =
      std::min(azimuth_distance_deg(predicted, front), azimuth_distance_deg(predicted, back));
  // The other line and the front-back track stand for a source heard while the body turns. A
  // stream without events for longer than a live stream's keep-alive (a dormant association
  // member) is matched by where it was only: its mirror, held since its last event, meets the
  // mirror of any other source the turn carries past it (2ψ − φ: the four-in-turn replay gave a
  // silent talker's stream the next talker's voice 35° away that way).
  if (static_cast<double>(o.time_ns - last_event_ns_) > settings_->stream_keepalive_ms * 1e6)
    return d;
  if (const Position other = other_side_position_at(o.time_ns); other.located())
    d = std::min({d, azimuth_distance_deg(other.azimuth_deg, front),
                  azimuth_distance_deg(other.azimuth_deg, back)});
  // And on the track the stream follows over the front-back window (its events are placed there).
  if (side_line_.valid()) {
    const double l = side_line_.at(o.time_ns);
    d = std::min({d, azimuth_distance_deg(l, front), azimuth_distance_deg(l, back)});
  }
  return d;
}

void Stream::vote(const std::vector<Label>& labels, Nanos t_ns) {
  const double age_s = static_cast<double>(t_ns - start_ns_) * 1e-9;
  const double weight = 1.0 + settings_->label_recency_gain_per_s * std::max(0.0, age_s);
  for (const auto& l : labels) add_votes(l.name, weight * l.probability);
}

void Stream::add_votes(const std::string& name, double votes) {
  auto it =
      std::find_if(votes_.begin(), votes_.end(), [&](const auto& v) { return v.first == name; });
  if (it == votes_.end())
    votes_.emplace_back(name, votes);
  else
    it->second += votes;
  label_ = std::max_element(votes_.begin(), votes_.end(), [](const auto& a, const auto& b) {
             return a.second < b.second;
           })->first;
}

std::vector<Label> Stream::labels() const {
  double total = 0.0;
  for (const auto& v : votes_) total += v.second;
  std::vector<Label> out;
  out.reserve(votes_.size());
  for (const auto& v : votes_) out.push_back(Label{v.first, total > 0 ? v.second / total : 0.0});
  std::stable_sort(out.begin(), out.end(),
                   [](const Label& a, const Label& b) { return a.probability > b.probability; });
  return out;
}

}  // namespace sigtrack::association

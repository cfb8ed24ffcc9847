#include "sigtrack/attention/focus_controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack::attention {

namespace {

constexpr double kNanosPerMs = 1e6;

double ms_between(Nanos from, Nanos to) { return static_cast<double>(to - from) / kNanosPerMs; }

bool is_visual(v1::StreamKind k) { return k == v1::STREAM_FACE || k == v1::STREAM_STEREO; }
// A member that still gets events (an unset state is taken as live: the publisher did not say).
bool is_live(const v1::Stream& s) {
  return s.state() != v1::STREAM_DORMANT && s.state() != v1::STREAM_ENDED;
}

std::size_t rank_of(const PriorityOrder& order, FocusClass c) {
  const auto it = std::find(order.begin(), order.end(), c);
  return static_cast<std::size_t>(it - order.begin());  // kFocusClasses if absent
}

std::string order_text(const PriorityOrder& order) {
  return fmt::format("[{}, {}, {}]", to_string(order[0]), to_string(order[1]), to_string(order[2]));
}

}  // namespace

// One snapshot, classified: the streams that are still there, which of them are members of an
// association, and the attendable top-level streams with their class.
struct FocusController::View {
  std::map<std::uint64_t, const v1::Stream*> live;
  std::set<std::uint64_t> members;
  std::vector<Candidate> candidates;
  double body_yaw_deg = 0.0;
  double velocity_deg_s = 0.0;

  const Candidate* candidate(std::uint64_t id) const {
    for (const auto& c : candidates)
      if (c.stream->id() == id) return &c;
    return nullptr;
  }
  std::set<std::uint64_t> members_of(std::uint64_t id) const {
    const auto it = live.find(id);
    if (it == live.end()) return {};
    return {it->second->member_ids().begin(), it->second->member_ids().end()};
  }
};

FocusController::FocusController(AttentionConfig config) : config_(std::move(config)) {}

void FocusController::on_motor_state(const MotorView& motor) { motor_ = motor; }

bool FocusController::same_source(const View& view, std::uint64_t a, std::uint64_t b) const {
  if (a == b) return true;
  auto ma = view.members_of(a);
  auto mb = view.members_of(b);
  if (a == focus_id_ && ma.empty()) ma = focus_members_;
  if (b == focus_id_ && mb.empty()) mb = focus_members_;
  if (a == challenger_id_ && ma.empty()) ma = challenger_members_;
  if (b == challenger_id_ && mb.empty()) mb = challenger_members_;
  if (ma.count(b) != 0 || mb.count(a) != 0) return true;
  return std::any_of(ma.begin(), ma.end(), [&](std::uint64_t m) { return mb.count(m) != 0; });
}

std::optional<FocusController::Candidate> FocusController::best_by(
    const View& view, const PriorityOrder& order, std::uint64_t exclude_id,
    const std::set<std::uint64_t>& prefer_ids, bool observed_only) const {
  const auto preferred = [&](const Candidate& c) {
    if (prefer_ids.count(c.stream->id()) != 0) return true;
    return std::any_of(c.stream->member_ids().begin(), c.stream->member_ids().end(),
                       [&](std::uint64_t m) { return prefer_ids.count(m) != 0; });
  };
  for (const FocusClass cls : order) {
    const Candidate* best = nullptr;
    for (const auto& c : view.candidates) {
      if (c.cls != cls || c.stream->id() == exclude_id) continue;
      if (observed_only && !c.observed) continue;
      if (best == nullptr) {
        best = &c;
        continue;
      }
      // The same source first (continuity), then the least turn, then the older stream.
      const bool pc = preferred(c), pb = preferred(*best);
      if (pc != pb) {
        if (pc) best = &c;
        continue;
      }
      const double tc =
          std::abs(geometry::angle_diff_deg(c.stream->azimuth_deg(), view.body_yaw_deg));
      const double tb =
          std::abs(geometry::angle_diff_deg(best->stream->azimuth_deg(), view.body_yaw_deg));
      if (tc < tb || (tc == tb && c.stream->id() < best->stream->id())) best = &c;
    }
    if (best != nullptr) return *best;
  }
  return std::nullopt;
}

std::optional<FocusController::Candidate> FocusController::best_at(const View& view,
                                                                   const PriorityOrder& order,
                                                                   double azimuth_deg,
                                                                   std::uint64_t exclude_id,
                                                                   bool observed_only) const {
  for (const FocusClass cls : order) {
    const Candidate* best = nullptr;
    double best_deg = 0.0;
    for (const auto& c : view.candidates) {
      if (c.cls != cls || c.stream->id() == exclude_id) continue;
      if (observed_only && !c.observed) continue;
      const double d = std::abs(geometry::angle_diff_deg(c.stream->azimuth_deg(), azimuth_deg));
      if (d > config_.same_direction_deg) continue;
      if (best == nullptr || d < best_deg) {
        best = &c;
        best_deg = d;
      }
    }
    if (best != nullptr) return *best;
  }
  return std::nullopt;
}

std::optional<FocusController::Successor> FocusController::successor(
    const View& view, const PriorityOrder& order, std::uint64_t exclude_id,
    const std::set<std::uint64_t>& prefer_ids, bool observed_only, bool place_first) const {
  if (place_first) {
    if (auto c = best_at(view, order, focus_azimuth_deg_, exclude_id, observed_only))
      return Successor{*c, true};
  }
  if (auto c = best_by(view, order, exclude_id, prefer_ids, observed_only))
    return Successor{*c, false};
  return std::nullopt;
}

void FocusController::take_focus(const Candidate& c, Nanos now_ns) {
  previous_focus_id_ = focus_id_;
  focus_id_ = c.stream->id();
  focus_class_ = c.cls;
  focus_azimuth_deg_ = c.stream->azimuth_deg();
  focus_since_ns_ = now_ns;
  focus_members_ = {c.stream->member_ids().begin(), c.stream->member_ids().end()};
  degraded_since_ns_.reset();
  unobserved_since_ns_.reset();
  challenger_id_ = 0;
  challenger_rule_ = v1::MotorCommand::RULE_UNSPECIFIED;
  challenger_members_.clear();
}

void FocusController::update_target(Nanos now_ns, bool new_focus) {
  const double jump_deg =
      target_yaw_deg_ ? std::abs(geometry::angle_diff_deg(focus_azimuth_deg_, *target_yaw_deg_))
                      : 180.0;
  if (jump_deg > config_.target_deadband_deg) target_yaw_deg_ = focus_azimuth_deg_;
  // A new turn starts the stall clock again (the body needs a moment to start); the small steps
  // of tracking a walking person do not, so a body stuck at its yaw limit is seen as stalled.
  if (new_focus || jump_deg > config_.on_target_deg) last_motion_ns_ = now_ns;
}

FocusDecision FocusController::finish(const View& view, Nanos now_ns, Rule rule, std::string reason,
                                      bool changed) {
  // The target follows the focus through the deadband ("smooth human tracking in spite of fine
  // vibration of stream direction", paper 2 §4); with nothing attended it holds.
  if (focus_id_ == 0) {
    if (!target_yaw_deg_) target_yaw_deg_ = view.body_yaw_deg;
  } else {
    update_target(now_ns, changed);
  }
  FocusDecision d;
  d.time_ns = now_ns;
  d.focus_stream_id = focus_id_;
  d.focus_class = focus_id_ == 0 ? v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED : focus_class_;
  d.focus_azimuth_deg = focus_azimuth_deg_;
  d.target_yaw_deg = *target_yaw_deg_;
  d.rule = rule;
  d.reason = std::move(reason);
  d.changed = changed;
  d.focus_since_ns = focus_since_ns_;
  d.previous_focus_stream_id = previous_focus_id_;
  d.turning = rule == v1::MotorCommand::RULE_KEEP_WHILE_TURNING;
  probe(view, now_ns, d);
  return d;
}

void FocusController::probe(const View& view, Nanos now_ns, FocusDecision& d) {
  for (auto it = probe_exhausted_.begin(); it != probe_exhausted_.end();)
    it = view.live.count(*it) == 0 ? probe_exhausted_.erase(it) : std::next(it);
  std::vector<const Candidate*> unresolved;
  if (config_.probe_deg > 0.0)
    for (const auto& c : view.candidates)
      if (c.cls == v1::MotorCommand::FOCUS_SOUND && c.stream->front_back_unresolved() &&
          probe_exhausted_.count(c.stream->id()) == 0)
        unresolved.push_back(&c);
  const auto stop = [&] {
    if (!probe_.active) return;
    probe_.active = false;
    last_motion_ns_ = now_ns;  // the focus's own target again: a new turn
  };
  const bool keeps =
      d.rule == v1::MotorCommand::RULE_KEEP || d.rule == v1::MotorCommand::RULE_KEEP_ASSOCIATION;
  if (unresolved.empty() || !keeps || focus_id_ == 0) {
    stop();
    return;
  }
  if (probe_.active && ms_between(probe_.since_ns, now_ns) >= config_.probe_max_ms) {
    for (const auto* c : unresolved) probe_exhausted_.insert(c->stream->id());
    stop();
    return;
  }
  if (!probe_.active) {
    // The focus's own turn first; a body stopped short of it is at its limit: probe away from it.
    const double off_deg = geometry::angle_diff_deg(*target_yaw_deg_, view.body_yaw_deg);
    const bool stalled = ms_between(last_motion_ns_, now_ns) > config_.stall_ms;
    if (std::abs(off_deg) > config_.on_target_deg && !stalled) return;
    double direction = 1.0;
    if (std::abs(off_deg) > config_.on_target_deg)
      direction = off_deg > 0.0 ? -1.0 : 1.0;
    else if (geometry::angle_diff_deg(unresolved.front()->stream->azimuth_deg(),
                                      view.body_yaw_deg) < 0.0)
      direction = -1.0;
    probe_ = Probe{true, view.body_yaw_deg, direction, now_ns, now_ns};
  } else {
    if (std::abs(view.velocity_deg_s) >= config_.stall_velocity_deg_s)
      probe_.leg_motion_ns = now_ns;
    // A leg ends once the body has stood still for stall_ms, there or at a limit: it then also
    // hears the source at rest (sound heard while the motor runs may be dropped,
    // sound_motor_noise).
    if (ms_between(probe_.leg_motion_ns, now_ns) > config_.stall_ms) {
      probe_.direction = -probe_.direction;
      probe_.leg_motion_ns = now_ns;
    }
  }
  std::string which;
  for (const auto* c : unresolved)
    which += fmt::format("{}{} ({:.1f} deg)", which.empty() ? "" : ", ", c->stream->id(),
                         c->stream->azimuth_deg());
  d.target_yaw_deg = geometry::wrap_deg(probe_.center_deg + probe_.direction * config_.probe_deg);
  d.rule = v1::MotorCommand::RULE_PROBE_FRONT_BACK;
  d.reason = fmt::format(
      "active audition: turning to {:.1f} deg ({:+.0f} about {:.1f}) to tell front from back of "
      "sound stream {}; {}",
      d.target_yaw_deg, probe_.direction * config_.probe_deg, probe_.center_deg, which, d.reason);
}

FocusDecision FocusController::decide(const v1::StreamSnapshot& snapshot, Nanos now_ns) {
  // ---- classify the snapshot
  View view;
  for (const auto& s : snapshot.streams()) {
    kinds_[s.id()] = s.kind();
    if (s.state() == v1::STREAM_ENDED) continue;
    view.live[s.id()] = &s;
    if (s.kind() == v1::STREAM_ASSOCIATION)
      for (const auto m : s.member_ids()) view.members.insert(m);
    first_seen_ns_.try_emplace(s.id(), now_ns);
  }
  // Forget what is neither in the snapshot nor a member of a live association.
  for (auto it = first_seen_ns_.begin(); it != first_seen_ns_.end();)
    it = (view.live.count(it->first) == 0 && view.members.count(it->first) == 0)
             ? first_seen_ns_.erase(it)
             : std::next(it);
  for (auto it = kinds_.begin(); it != kinds_.end();)
    it = (view.live.count(it->first) == 0 && view.members.count(it->first) == 0 &&
          it->first != focus_id_ && focus_members_.count(it->first) == 0)
             ? kinds_.erase(it)
             : std::next(it);

  // Which sides (auditory, visual) an association has, and which of them still get events. The
  // auditory side is live when one of its sound streams is: a speaker stream has no direction,
  // and the one speaker stream takes every talker's events (paper 2 §3.5), so its events say
  // that someone talks, not that this association's person does. Only an association without a
  // sound member (a face named by voice) counts its speaker stream as the live auditory side.
  const auto sides = [&](const v1::Stream& a, bool& audio, bool& visual, bool& audio_live,
                         bool& visual_live) {
    audio = visual = audio_live = visual_live = false;
    bool has_sound = false, speaker_live = false;
    for (const auto m : a.member_ids()) {
      const auto k = kinds_.find(m);
      if (k == kinds_.end()) continue;
      const auto l = view.live.find(m);
      const bool live = l != view.live.end() && is_live(*l->second);
      if (k->second == v1::STREAM_SOUND) {
        audio = has_sound = true;
        audio_live = audio_live || live;
      } else if (k->second == v1::STREAM_SPEAKER) {
        audio = true;
        speaker_live = speaker_live || live;
      } else if (is_visual(k->second)) {
        visual = true;
        visual_live = visual_live || live;
      }
    }
    if (!has_sound) audio_live = speaker_live;
  };
  for (const auto& [id, s] : view.live) {
    if (view.members.count(id) != 0) continue;  // attended through its association
    // A young stream joining another (sig-association's joining_id) is that stream's person, not
    // another one to turn to.
    if (s->joining_id() != 0 && view.live.count(s->joining_id()) != 0) continue;
    Candidate c{s, v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED, first_seen_ns_[id]};
    if (s->kind() == v1::STREAM_ASSOCIATION) {
      bool audio = false, visual = false, al = false, vl = false;
      sides(*s, audio, visual, al, vl);
      c.observed = (audio && al) || (visual && vl);
      c.cls = audio && !visual   ? v1::MotorCommand::FOCUS_SOUND
              : visual && !audio ? v1::MotorCommand::FOCUS_VISUAL
                                 : v1::MotorCommand::FOCUS_ASSOCIATED;
    } else if (s->kind() == v1::STREAM_SOUND) {
      c.cls = v1::MotorCommand::FOCUS_SOUND;
    } else if (is_visual(s->kind())) {
      c.cls = v1::MotorCommand::FOCUS_VISUAL;
    } else {
      continue;  // a speaker stream alone has no direction to turn to
    }
    // A stream must have lasted a little before it can move the head (not a lone false alarm).
    const bool times_unknown = s->start_time_ns() == 0 && s->last_event_time_ns() == 0;
    if (s->kind() != v1::STREAM_ASSOCIATION && !times_unknown &&
        ms_between(s->start_time_ns(), s->last_event_time_ns()) < config_.min_stream_span_ms)
      continue;
    view.candidates.push_back(c);
  }

  // ---- where the body is and whether it moves
  if (motor_) {
    view.body_yaw_deg = motor_->body_yaw_deg;
    view.velocity_deg_s = motor_->velocity_deg_s;
  } else {
    view.body_yaw_deg = snapshot.body_yaw_deg();
    if (last_snapshot_yaw_ && now_ns > last_snapshot_yaw_->first)
      view.velocity_deg_s =
          geometry::angle_diff_deg(view.body_yaw_deg, last_snapshot_yaw_->second) /
          (static_cast<double>(now_ns - last_snapshot_yaw_->first) / 1e9);
    last_snapshot_yaw_ = {now_ns, view.body_yaw_deg};
  }
  if (first_) {
    last_motion_ns_ = now_ns;
    first_ = false;
  }
  if (std::abs(view.velocity_deg_s) >= config_.stall_velocity_deg_s) last_motion_ns_ = now_ns;

  // ---- no focus: take the best stream by priority
  if (focus_id_ == 0) {
    if (const auto best = best_by(view, config_.priority, 0, {})) {
      take_focus(*best, now_ns);
      return finish(
          view, now_ns, v1::MotorCommand::RULE_ACQUIRE,
          fmt::format("no focus: stream {} ({}, {:.1f} deg) is the best by priority {}", focus_id_,
                      to_string(focus_class_), focus_azimuth_deg_, order_text(config_.priority)),
          true);
    }
    return finish(view, now_ns, v1::MotorCommand::RULE_IDLE, "no stream to attend", false);
  }

  // ---- the focus is gone (ended, or now a member of an association)
  // A focus that became a member of an association is still there: that association then
  // challenges it (step 1) through the hysteresis like any other, so an association made and
  // broken on alternate snapshots cannot flip the focus back and forth.
  const auto focus_it = view.live.find(focus_id_);
  if (focus_it == view.live.end()) {
    const std::uint64_t old = focus_id_;
    std::set<std::uint64_t> same = focus_members_;
    same.insert(old);
    // The association that holds the old focus is the same source: step 1 at once.
    for (const auto& c : view.candidates) {
      if (c.stream->kind() != v1::STREAM_ASSOCIATION || c.stream->id() == old) continue;
      const auto& m = c.stream->member_ids();
      if (std::any_of(m.begin(), m.end(), [&](std::uint64_t x) { return same.count(x) != 0; })) {
        take_focus(c, now_ns);
        return finish(view, now_ns, v1::MotorCommand::RULE_FOLLOW_ASSOCIATION,
                      fmt::format("step 1: focus {} ended; association stream {} ({}) holds it",
                                  old, focus_id_, to_string(focus_class_)),
                      true);
      }
    }
    const bool hold = degraded_since_ns_.has_value();
    const double held_s = hold ? ms_between(*degraded_since_ns_, now_ns) / 1000.0 : 0.0;
    const auto& order = hold ? config_.release_priority : config_.priority;
    // Where the focus was, first (ours): a talker's stream that ended in a pause, or merged into
    // its duplicate, has its successor there; the priorities then decide among the others (the
    // papers' rule for a lost focus), so the head does not swing to any stream of a higher
    // class elsewhere each time one of its own person's streams ends.
    const auto best = successor(view, order, old, same, false, !hold);
    const Rule rule =
        hold ? v1::MotorCommand::RULE_HOLD_EXPIRED : v1::MotorCommand::RULE_FOCUS_LOST;
    const std::string why =
        hold ? fmt::format("step 3: association {} ended after lacking a side for {:.1f} s", old,
                           held_s)
             : fmt::format("focus stream {} ended", old);
    if (best) {
      take_focus(best->candidate, now_ns);
      return finish(view, now_ns, rule,
                    fmt::format("{}: stream {} ({}, {:.1f} deg) {} {}", why, focus_id_,
                                to_string(focus_class_), focus_azimuth_deg_,
                                best->at_place ? "at its place, by"
                                : hold         ? "by release priority"
                                               : "by priority",
                                order_text(order)),
                    true);
    }
    previous_focus_id_ = focus_id_;
    focus_id_ = 0;
    focus_members_.clear();
    degraded_since_ns_.reset();
    unobserved_since_ns_.reset();
    challenger_id_ = 0;
    challenger_members_.clear();
    return finish(view, now_ns, rule, why + ": nothing else to attend", true);
  }

  // ---- the focus is there: follow it
  const v1::Stream& focus = *focus_it->second;
  focus_azimuth_deg_ = focus.azimuth_deg();
  focus_members_ = {focus.member_ids().begin(), focus.member_ids().end()};
  if (const auto* fc = view.candidate(focus_id_)) focus_class_ = fc->cls;
  std::string missing_side;
  bool observed = true;  // some member still gets events
  if (focus.kind() == v1::STREAM_ASSOCIATION) {
    bool audio = false, visual = false, al = false, vl = false;
    sides(focus, audio, visual, al, vl);
    if (audio && !al) missing_side = "auditory";
    if (visual && !vl) missing_side = missing_side.empty() ? "visual" : "auditory and visual";
    observed = (audio && al) || (visual && vl);
  }
  if (missing_side.empty()) {
    degraded_since_ns_.reset();
  } else if (!degraded_since_ns_) {
    degraded_since_ns_ = now_ns;
  }
  // Step 2 keeps an association while one of its streams is missing and another still observes
  // the person ("one of the visual and auditory streams terminates", paper 1 §4.4). With every
  // side missing nothing observes anybody there any more: the focus is lost, as when a stream
  // ends (a silent talker's sound-only association would otherwise hold the head for 3 s while
  // the next talker speaks). With nothing else to attend, it stays; and it goes only to a stream
  // that observes somebody (two associations with no side left would hand the focus to each
  // other at every snapshot).
  // A talker's pause between phrases also leaves no side live for a moment (its sound member is
  // dormant after 500 ms without events), so the hand-over waits unobserved_release_ms (ours),
  // and goes to what observes somebody at the association's place first (its person's face or
  // body stream not yet a member), then by priority.
  if (observed) {
    unobserved_since_ns_.reset();
  } else if (!unobserved_since_ns_) {
    unobserved_since_ns_ = now_ns;
  }
  if (!observed && ms_between(*unobserved_since_ns_, now_ns) >= config_.unobserved_release_ms) {
    if (const auto best = successor(view, config_.priority, focus_id_, {}, true, true)) {
      const std::uint64_t old = focus_id_;
      const double quiet_s = ms_between(*unobserved_since_ns_, now_ns) / 1000.0;
      take_focus(best->candidate, now_ns);
      return finish(
          view, now_ns, v1::MotorCommand::RULE_FOCUS_LOST,
          fmt::format("association {} has had no side that gets events for {:.1f} s: "
                      "stream {} ({}, {:.1f} deg) {} {}",
                      old, quiet_s, focus_id_, to_string(focus_class_), focus_azimuth_deg_,
                      best->at_place ? "at its place, by" : "by priority",
                      order_text(config_.priority)),
          true);
    }
  }
  // Track the focus's direction now, so that "turning" below compares with the current target.
  update_target(now_ns, false);

  // Step 3: the focused association has lacked a side for focus_hold_ms.
  if (degraded_since_ns_ && ms_between(*degraded_since_ns_, now_ns) >= config_.focus_hold_ms) {
    const double held_s = ms_between(*degraded_since_ns_, now_ns) / 1000.0;
    if (const auto best = best_by(view, config_.release_priority, focus_id_, {})) {
      const std::uint64_t old = focus_id_;
      take_focus(*best, now_ns);
      return finish(
          view, now_ns, v1::MotorCommand::RULE_HOLD_EXPIRED,
          fmt::format("step 3: association {} lacked its {} side for {:.1f} s: stream {} ({}, "
                      "{:.1f} deg) by release priority {}",
                      old, missing_side, held_s, focus_id_, to_string(focus_class_),
                      focus_azimuth_deg_, order_text(config_.release_priority)),
          true);
    }
  }

  // Step 4: turning to bring the focused sound into view.
  const bool stalled = ms_between(last_motion_ns_, now_ns) > config_.stall_ms;
  const bool turning = config_.keep_focus_while_turning && !probe_.active &&
                       focus_class_ == v1::MotorCommand::FOCUS_SOUND &&
                       std::abs(geometry::angle_diff_deg(*target_yaw_deg_, view.body_yaw_deg)) >
                           config_.on_target_deg &&
                       !stalled;

  // The challengers, in precedence order.
  struct Challenge {
    const Candidate* c;
    Rule rule;
  };
  std::vector<Challenge> challenges;
  const std::size_t focus_rank = rank_of(config_.priority, focus_class_);
  const bool dwelt = ms_between(focus_since_ns_, now_ns) >= config_.min_dwell_ms;
  const auto by_turn = [&](std::vector<Challenge>& v) {
    std::stable_sort(v.begin(), v.end(), [&](const Challenge& a, const Challenge& b) {
      const auto ra = rank_of(config_.priority, a.c->cls), rb = rank_of(config_.priority, b.c->cls);
      if (ra != rb) return ra < rb;
      return std::abs(geometry::angle_diff_deg(a.c->stream->azimuth_deg(), view.body_yaw_deg)) <
             std::abs(geometry::angle_diff_deg(b.c->stream->azimuth_deg(), view.body_yaw_deg));
    });
  };
  for (const auto& c : view.candidates) {  // step 1: a new association holding the focus's members
    if (c.stream->id() == focus_id_ || c.stream->kind() != v1::STREAM_ASSOCIATION) continue;
    if (c.first_seen_ns > focus_since_ns_ && same_source(view, c.stream->id(), focus_id_))
      challenges.push_back({&c, v1::MotorCommand::RULE_FOLLOW_ASSOCIATION});
  }
  if (!turning && dwelt) {
    std::vector<Challenge> priority, associations;
    for (const auto& c : view.candidates) {
      if (c.stream->id() == focus_id_ || c.first_seen_ns <= focus_since_ns_) continue;
      if (same_source(view, c.stream->id(), focus_id_)) continue;
      const bool elsewhere =
          std::abs(geometry::angle_diff_deg(c.stream->azimuth_deg(), focus_azimuth_deg_)) >
          config_.same_direction_deg;
      // A new associated stream is step 1 whatever its rank; others need the rank and another
      // direction.
      if (c.cls == v1::MotorCommand::FOCUS_ASSOCIATED)
        associations.push_back({&c, v1::MotorCommand::RULE_NEW_ASSOCIATION});
      else if (rank_of(config_.priority, c.cls) < focus_rank && elsewhere)
        priority.push_back({&c, v1::MotorCommand::RULE_PRIORITY});
    }
    by_turn(priority);
    by_turn(associations);
    challenges.insert(challenges.end(), priority.begin(), priority.end());
    challenges.insert(challenges.end(), associations.begin(), associations.end());
  }

  // Hysteresis: the challenger already being confirmed keeps its place while it (or the same
  // source) still challenges, so two streams winning by turns cannot restart each other's count.
  const Challenge* chosen = nullptr;
  if (challenger_id_ != 0)
    for (const auto& ch : challenges)
      if (same_source(view, ch.c->stream->id(), challenger_id_)) {
        chosen = &ch;
        break;
      }
  if (chosen == nullptr && !challenges.empty()) {
    chosen = &challenges.front();
    challenger_since_ns_ = now_ns;
  }
  std::string pending;
  if (chosen == nullptr) {
    challenger_id_ = 0;
    challenger_rule_ = v1::MotorCommand::RULE_UNSPECIFIED;
    challenger_members_.clear();
  } else {
    challenger_id_ = chosen->c->stream->id();
    challenger_rule_ = chosen->rule;
    challenger_members_ = {chosen->c->stream->member_ids().begin(),
                           chosen->c->stream->member_ids().end()};
    const double waited_ms = ms_between(challenger_since_ns_, now_ns);
    if (waited_ms >= config_.switch_confirm_ms) {
      const std::uint64_t old = focus_id_;
      const FocusClass old_class = focus_class_;
      const Rule rule = chosen->rule;
      take_focus(*chosen->c, now_ns);
      std::string why;
      if (rule == v1::MotorCommand::RULE_FOLLOW_ASSOCIATION)
        why = fmt::format("step 1: association stream {} ({}) holds the focus {}'s source",
                          focus_id_, to_string(focus_class_), old);
      else if (rule == v1::MotorCommand::RULE_PRIORITY)
        why = fmt::format("new {} stream {} at {:.1f} deg ranks above the {} focus {} ({})",
                          to_string(focus_class_), focus_id_, focus_azimuth_deg_,
                          to_string(old_class), old, order_text(config_.priority));
      else
        why = fmt::format("step 1: new association stream {} at {:.1f} deg (focus was {})",
                          focus_id_, focus_azimuth_deg_, old);
      return finish(view, now_ns, rule, why + fmt::format(", confirmed over {:.0f} ms", waited_ms),
                    true);
    }
    pending = fmt::format("; stream {} challenges ({}) for {:.0f} of {:.0f} ms", challenger_id_,
                          rule_name(challenger_rule_), waited_ms, config_.switch_confirm_ms);
  }

  if (turning)
    return finish(view, now_ns, v1::MotorCommand::RULE_KEEP_WHILE_TURNING,
                  fmt::format("step 4: turning to sound stream {} (body {:.1f} deg, target {:.1f} "
                              "deg): the focus stays{}",
                              focus_id_, view.body_yaw_deg, *target_yaw_deg_, pending),
                  false);
  if (degraded_since_ns_)
    return finish(
        view, now_ns, v1::MotorCommand::RULE_KEEP_ASSOCIATION,
        fmt::format("step 2: association {} keeps the focus without its {} side "
                    "({:.1f} of {:.1f} s){}",
                    focus_id_, missing_side, ms_between(*degraded_since_ns_, now_ns) / 1000.0,
                    config_.focus_hold_ms / 1000.0, pending),
        false);
  return finish(view, now_ns, v1::MotorCommand::RULE_KEEP,
                fmt::format("tracking stream {} ({}, {:.1f} deg){}", focus_id_,
                            to_string(focus_class_), focus_azimuth_deg_, pending),
                false);
}

v1::MotorCommand to_motor_command(const FocusDecision& d) {
  v1::MotorCommand c;
  c.set_target_yaw_deg(d.target_yaw_deg);
  c.set_focus_stream_id(d.focus_stream_id);
  c.set_reason(d.reason);
  c.set_rule(d.rule);
  c.set_focus_class(d.focus_class);
  c.set_focus_azimuth_deg(d.focus_azimuth_deg);
  c.set_focus_since_ns(d.focus_since_ns);
  c.set_previous_focus_stream_id(d.previous_focus_stream_id);
  c.set_turning(d.turning);
  return c;
}

}  // namespace sigtrack::attention

#pragma once
// Focus-of-attention control (paper 1 §4.4, paper 2 §3.6): stream snapshots from association
// and the motor's state in, the focus stream and a motor command out, each with the rule that
// produced it. A pure library: no I/O, no clock of its own (the caller passes the time, in
// practice the snapshot's capture time).
//
// What is attended. Only top-level streams: a stream that is a member of an association stream
// is attended through it. Each has a class by the modalities it carries (types.hpp): sound only,
// associated (auditory and visual), visual only. Streams whose events span less than
// min_stream_span_ms are not attended yet (a lone false alarm).
//
// The rules, checked in this order each snapshot:
//   FOCUS_LOST     the focused stream ended: the best stream by `priority` at once (an
//                  association that holds the old focus first: the same person,
//                  FOLLOW_ASSOCIATION); if the old focus was an association lacking a side, this is
//                  step 3 (HOLD_EXPIRED, by `release_priority`) instead.
//   ACQUIRE        no focus: the best stream by `priority` at once.
//   FOLLOW_ASSOCIATION  (step 1) a new association stream holds the focus stream or shares a
//                  member with it: it is the same source, better known; the focus moves to it
//                  (a focus that became a member stays the focus until then).
//   HOLD_EXPIRED   (step 3) the focused association has lacked its auditory or its visual side
//                  (a member dormant or gone) for focus_hold_ms: the best other stream by
//                  `release_priority` ((a) associated, (b) auditory, (c) visual) at once.
//   KEEP_WHILE_TURNING (step 4) the focus is a sound only and the body is still turning to it
//                  (farther than on_target_deg from the target and not stalled): nothing but
//                  FOLLOW_ASSOCIATION may take the focus.
//   PRIORITY       a stream that appeared after the focus was taken, of a class ranked above the
//                  focus's, from another direction (> same_direction_deg): paper 2's t6, "when a
//                  sound stream out of the visual field is created, SIG's attention is changed".
//   NEW_ASSOCIATION (step 1) an associated stream that appeared after the focus was taken.
//   KEEP_ASSOCIATION (step 2) the focused association lacks a side: keep it.
//   KEEP           nothing calls for a change: track the focus.
//   PROBE_FRONT_BACK (active audition) KEEP or KEEP_ASSOCIATION, while an attendable sound-only
//                  stream is front_back_unresolved and the focus needs no turn (on target, or the
//                  body stopped, e.g. at its yaw limit): the focus stays, and the target turns
//                  probe_deg one way and back about the body's yaw, each leg until the body has
//                  stood still for stall_ms; after probe_max_ms it gives up on the streams still
//                  unresolved (never probed again). Two ears hear a source behind
//                  at its front image; the turn is what tells the two apart (sig-association).
//   IDLE           nothing to attend: hold the last target.
// Hysteresis: a challenger (FOLLOW_ASSOCIATION, PRIORITY, NEW_ASSOCIATION) takes the focus only
// after winning for switch_confirm_ms without a break (a challenger that is the same source as
// the previous one, e.g. a sound stream and the association that absorbed it, continues the
// count), and PRIORITY / NEW_ASSOCIATION only after the focus has been held min_dwell_ms. The
// target yaw follows the focus's direction through a deadband of target_deadband_deg.

#include <map>
#include <optional>
#include <set>

#include "sigtrack/attention/types.hpp"

namespace sigtrack::attention {

class FocusController {
 public:
  explicit FocusController(AttentionConfig config);

  // The motor's latest state (world yaw, velocity). Without any, the snapshot's body_yaw_deg
  // is the body and its change from snapshot to snapshot the velocity.
  void on_motor_state(const MotorView& motor);
  // One decision per snapshot, at `now_ns` (times must not go backwards).
  FocusDecision decide(const v1::StreamSnapshot& snapshot, Nanos now_ns);

  const AttentionConfig& config() const { return config_; }
  std::uint64_t focus_stream_id() const { return focus_id_; }

 private:
  struct Candidate {
    const v1::Stream* stream = nullptr;
    FocusClass cls = v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED;
    Nanos first_seen_ns = 0;
    bool observed = true;  // an association: some side still gets events
  };
  struct View;  // one snapshot, classified (focus_controller.cpp)

  std::optional<Candidate> best_by(const View& view, const PriorityOrder& order,
                                   std::uint64_t exclude_id,
                                   const std::set<std::uint64_t>& prefer_ids,
                                   bool observed_only = false) const;
  // The candidate within same_direction_deg of `azimuth_deg` (world), by `order` and then the
  // nearest: where a focus that ended or went quiet was, most likely the same person.
  std::optional<Candidate> best_at(const View& view, const PriorityOrder& order, double azimuth_deg,
                                   std::uint64_t exclude_id, bool observed_only) const;
  // Who takes over a focus that ended or went quiet: what is at its place (best_at) when
  // `place_first`, else the best by `order` (best_by); at_place says which.
  struct Successor {
    Candidate candidate;
    bool at_place = false;
  };
  std::optional<Successor> successor(const View& view, const PriorityOrder& order,
                                     std::uint64_t exclude_id,
                                     const std::set<std::uint64_t>& prefer_ids, bool observed_only,
                                     bool place_first) const;
  bool same_source(const View& view, std::uint64_t a, std::uint64_t b) const;
  void take_focus(const Candidate& c, Nanos now_ns);
  // The target follows the focus's direction through the deadband.
  void update_target(Nanos now_ns, bool new_focus);
  FocusDecision finish(const View& view, Nanos now_ns, Rule rule, std::string reason, bool changed);
  // Active audition: a decision that keeps the focus, and needs no turn of its own, turns the
  // head a little instead while an attendable sound-only stream's front and back are not told
  // apart (PROBE_FRONT_BACK; AttentionConfig::probe_deg).
  void probe(const View& view, Nanos now_ns, FocusDecision& d);

  AttentionConfig config_;
  // The focus.
  std::uint64_t focus_id_ = 0;
  FocusClass focus_class_ = v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED;
  double focus_azimuth_deg_ = 0.0;
  Nanos focus_since_ns_ = 0;
  std::uint64_t previous_focus_id_ = 0;
  std::set<std::uint64_t> focus_members_;     // of the focus, when it is an association
  std::optional<Nanos> degraded_since_ns_;    // the focused association lacks a side since
  std::optional<Nanos> unobserved_since_ns_;  // ... and has no side that gets events since
  // The command.
  std::optional<double> target_yaw_deg_;
  Nanos last_motion_ns_ = 0;  // the body last moved, or the target last changed
  // The challenger being confirmed (hysteresis).
  std::uint64_t challenger_id_ = 0;
  Rule challenger_rule_ = v1::MotorCommand::RULE_UNSPECIFIED;
  Nanos challenger_since_ns_ = 0;
  std::set<std::uint64_t> challenger_members_;  // so it is known after it left a snapshot
  // Bookkeeping over snapshots.
  std::map<std::uint64_t, Nanos> first_seen_ns_;
  std::map<std::uint64_t, v1::StreamKind> kinds_;  // also of members that left the snapshot
  std::optional<MotorView> motor_;
  std::optional<std::pair<Nanos, double>> last_snapshot_yaw_;  // (time, yaw) without a motor
  // Active audition: the probe in progress, and the streams it gave up on.
  struct Probe {
    bool active = false;
    double center_deg = 0.0;  // the body's yaw when it began
    double direction = 1.0;   // the leg in progress turns to center + direction × probe_deg
    Nanos since_ns = 0;
    Nanos leg_motion_ns = 0;  // the body last moved in this leg (or the leg began)
  };
  Probe probe_;
  std::set<std::uint64_t> probe_exhausted_;  // probed for probe_max_ms, still unresolved
  bool first_ = true;
};

// The motor command of a decision (header left for the caller to stamp).
v1::MotorCommand to_motor_command(const FocusDecision& decision);

}  // namespace sigtrack::attention

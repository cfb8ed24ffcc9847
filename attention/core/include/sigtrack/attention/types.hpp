#pragma once
// The settings of focus-of-attention control and the decision it hands out (paper 1 §4.4,
// paper 2 §3.6). Header only: the parts and the app share these.

#include <array>
#include <cctype>
#include <cstdint>
#include <string>

#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::attention {

using Nanos = std::int64_t;
using Rule = v1::MotorCommand::Rule;
using FocusClass = v1::MotorCommand::FocusClass;

// The three kinds of thing the papers rank: "an auditory stream has the highest priority, an
// associated stream has the second priority, and a visual stream has the third priority".
// A top-level stream (one that is not a member of an association stream) is one of them by the
// modalities it carries: sound/speaker streams (and associations of those only) are auditory,
// face/stereo streams (and associations of those only) visual, an association of both associated.
inline constexpr std::size_t kFocusClasses = 3;
using PriorityOrder = std::array<FocusClass, kFocusClasses>;  // best first

struct AttentionConfig {
  PriorityOrder priority{v1::MotorCommand::FOCUS_SOUND, v1::MotorCommand::FOCUS_ASSOCIATED,
                         v1::MotorCommand::FOCUS_VISUAL};
  PriorityOrder release_priority{v1::MotorCommand::FOCUS_ASSOCIATED, v1::MotorCommand::FOCUS_SOUND,
                                 v1::MotorCommand::FOCUS_VISUAL};
  double focus_hold_ms = 3000.0;
  bool keep_focus_while_turning = true;
  double on_target_deg = 5.0;
  double stall_velocity_deg_s = 2.0;
  double stall_ms = 500.0;
  double same_direction_deg = 10.0;
  double switch_confirm_ms = 300.0;
  double min_dwell_ms = 1000.0;
  double target_deadband_deg = 2.0;
  double min_stream_span_ms = 150.0;
  double unobserved_release_ms = 1000.0;
  // Active audition (0: off): a sound-only stream whose front and back are not told apart yet
  // (sig-association's front_back_unresolved) makes the head turn probe_deg one way and back
  // about where it is; a probe that has lasted probe_max_ms gives up on the streams it left
  // unresolved.
  double probe_deg = 15.0;
  double probe_max_ms = 4000.0;
};

// Where the body is, from the motor's state (world frame).
struct MotorView {
  double body_yaw_deg = 0.0;
  double velocity_deg_s = 0.0;
};

// One decision: what to look at, where to turn, and which rule said so.
struct FocusDecision {
  Nanos time_ns = 0;
  std::uint64_t focus_stream_id = 0;  // 0 = nothing attended
  FocusClass focus_class = v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED;
  double focus_azimuth_deg = 0.0;  // the focus stream's world azimuth now
  double target_yaw_deg = 0.0;     // commanded world yaw (focus direction through the deadband)
  Rule rule = v1::MotorCommand::RULE_UNSPECIFIED;
  std::string reason;    // the rule in words, with the streams it concerns
  bool changed = false;  // the focus stream differs from the previous decision's
  bool turning = false;  // step 4 in force
  Nanos focus_since_ns = 0;
  std::uint64_t previous_focus_stream_id = 0;
};

// "sound", "associated", "visual" (the config file's words) and back.
inline const char* to_string(FocusClass c) {
  switch (c) {
    case v1::MotorCommand::FOCUS_SOUND:
      return "sound";
    case v1::MotorCommand::FOCUS_ASSOCIATED:
      return "associated";
    case v1::MotorCommand::FOCUS_VISUAL:
      return "visual";
    default:
      return "none";
  }
}

// The rule's short name as the log and the timeline print it (the enum without "RULE_", lower).
inline std::string rule_name(Rule rule) {
  std::string name = v1::MotorCommand::Rule_Name(rule);
  if (name.rfind("RULE_", 0) == 0) name = name.substr(5);
  for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return name;
}

}  // namespace sigtrack::attention

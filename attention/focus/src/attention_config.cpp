#include "sigtrack/attention/attention_config.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace sigtrack::attention {

std::optional<FocusClass> parse_focus_class(std::string_view word) {
  if (word == "sound") return v1::MotorCommand::FOCUS_SOUND;
  if (word == "associated") return v1::MotorCommand::FOCUS_ASSOCIATED;
  if (word == "visual") return v1::MotorCommand::FOCUS_VISUAL;
  return std::nullopt;
}

namespace {

// A list of the three classes, each once, best first.
PriorityOrder read_order(const config::Section& s, std::string_view key) {
  const auto words = s.required<std::vector<std::string>>(key);
  if (words.size() != kFocusClasses)
    throw s.error(key, fmt::format("expected the 3 classes [sound, associated, visual] in order "
                                   "of priority, got {} entries",
                                   words.size()));
  PriorityOrder order{};
  for (std::size_t i = 0; i < kFocusClasses; ++i) {
    const auto c = parse_focus_class(words[i]);
    if (!c)
      throw s.error_at_element(key, i,
                               fmt::format("'{}' is not a stream class: expected sound, "
                                           "associated or visual",
                                           words[i]));
    if (std::find(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(i), *c) !=
        order.begin() + static_cast<std::ptrdiff_t>(i))
      throw s.error_at_element(key, i, fmt::format("'{}' is listed twice", words[i]));
    order[i] = *c;
  }
  return order;
}

}  // namespace

// Every key is required: config/attention.yaml is where the numbers live, not this file.
AttentionConfig load_attention_config(const config::Section& s) {
  AttentionConfig c;
  c.priority = read_order(s, "priority");
  c.release_priority = read_order(s, "release_priority");
  c.focus_hold_ms = s.required_in_range<double>("focus_hold_ms", 0.0, 600'000.0);
  c.keep_focus_while_turning = s.required<bool>("keep_focus_while_turning");
  c.on_target_deg = s.required_in_range<double>("on_target_deg", 0.0, 180.0);
  c.stall_velocity_deg_s = s.required_in_range<double>("stall_velocity_deg_s", 0.0, 10'000.0);
  c.stall_ms = s.required_in_range<double>("stall_ms", 0.0, 600'000.0);
  c.same_direction_deg = s.required_in_range<double>("same_direction_deg", 0.0, 180.0);
  c.switch_confirm_ms = s.required_in_range<double>("switch_confirm_ms", 0.0, 600'000.0);
  c.min_dwell_ms = s.required_in_range<double>("min_dwell_ms", 0.0, 600'000.0);
  c.target_deadband_deg = s.required_in_range<double>("target_deadband_deg", 0.0, 180.0);
  c.min_stream_span_ms = s.required_in_range<double>("min_stream_span_ms", 0.0, 600'000.0);
  c.unobserved_release_ms = s.required_in_range<double>("unobserved_release_ms", 0.0, 600'000.0);
  c.probe_deg = s.required_in_range<double>("probe_deg", 0.0, 90.0);
  c.probe_max_ms = s.required_in_range<double>("probe_max_ms", 0.0, 600'000.0);
  return c;
}

}  // namespace sigtrack::attention

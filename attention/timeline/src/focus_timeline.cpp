#include "sigtrack/attention/focus_timeline.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <ostream>

namespace sigtrack::attention {

void FocusTimeline::add(const v1::MotorCommand& c, Nanos time_ns) {
  if (segments_.empty() || segments_.back().focus_stream_id != c.focus_stream_id()) {
    FocusSegment s;
    s.start_ns = time_ns;
    s.focus_stream_id = c.focus_stream_id();
    s.focus_class = c.focus_class();
    s.rule = c.rule();
    s.reason = c.reason();
    s.start_target_yaw_deg = c.target_yaw_deg();
    segments_.push_back(std::move(s));
  }
  auto& s = segments_.back();
  s.end_ns = time_ns;
  s.end_target_yaw_deg = c.target_yaw_deg();
  // The class may change within a segment (a sound focus that became associated); keep the last.
  if (c.focus_class() != v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED) s.focus_class = c.focus_class();
  ++s.commands;
}

void write_timeline_jsonl(std::ostream& out, const std::vector<FocusSegment>& segments) {
  for (const auto& s : segments) {
    nlohmann::json j;
    j["start_s"] = static_cast<double>(s.start_ns) / 1e9;
    j["end_s"] = static_cast<double>(s.end_ns) / 1e9;
    j["focus_stream_id"] = s.focus_stream_id;
    j["focus_class"] = to_string(s.focus_class);
    j["rule"] = rule_name(s.rule);
    j["reason"] = s.reason;
    j["start_target_yaw_deg"] = s.start_target_yaw_deg;
    j["end_target_yaw_deg"] = s.end_target_yaw_deg;
    j["commands"] = s.commands;
    out << j.dump() << '\n';
  }
}

std::string timeline_table(const std::vector<FocusSegment>& segments) {
  std::string t;
  for (const auto& s : segments) {
    const std::string who =
        s.focus_stream_id == 0
            ? std::string("nothing")
            : fmt::format("stream {} ({})", s.focus_stream_id, to_string(s.focus_class));
    t +=
        fmt::format("{:7.2f} s - {:7.2f} s  {:<24} yaw {:7.1f} -> {:7.1f} deg  {}: {}\n",
                    static_cast<double>(s.start_ns) / 1e9, static_cast<double>(s.end_ns) / 1e9, who,
                    s.start_target_yaw_deg, s.end_target_yaw_deg, rule_name(s.rule), s.reason);
  }
  return t;
}

}  // namespace sigtrack::attention

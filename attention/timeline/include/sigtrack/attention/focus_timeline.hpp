#pragma once
// The focus over time: one segment per span during which the same stream was attended (or
// nothing was), with the rule that started it. Built from the motor commands, so it reads a
// batch run's output as well as a recording of a live one (sig-bag). Pure: the app writes it.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "sigtrack/attention/types.hpp"

namespace sigtrack::attention {

struct FocusSegment {
  Nanos start_ns = 0;
  Nanos end_ns = 0;                   // time of the last command of the segment
  std::uint64_t focus_stream_id = 0;  // 0 = nothing attended
  FocusClass focus_class = v1::MotorCommand::FOCUS_CLASS_UNSPECIFIED;
  Rule rule = v1::MotorCommand::RULE_UNSPECIFIED;  // the rule that started the segment
  std::string reason;                              // ... in words
  double start_target_yaw_deg = 0.0;
  double end_target_yaw_deg = 0.0;
  std::size_t commands = 0;
};

class FocusTimeline {
 public:
  // Commands in time order; `time_ns` is the command's capture time.
  void add(const v1::MotorCommand& command, Nanos time_ns);
  const std::vector<FocusSegment>& segments() const { return segments_; }
  // Focus changes: segments after the first.
  std::size_t changes() const { return segments_.empty() ? 0 : segments_.size() - 1; }

 private:
  std::vector<FocusSegment> segments_;
};

// One JSON object per segment and line: start_s, end_s, focus_stream_id, focus_class, rule,
// reason, start_target_yaw_deg, end_target_yaw_deg, commands. Times in seconds of the time base.
void write_timeline_jsonl(std::ostream& out, const std::vector<FocusSegment>& segments);
// A table for people: "  1.20 s -  9.80 s  stream 4 (sound)  acquire  no focus: ...".
std::string timeline_table(const std::vector<FocusSegment>& segments);

}  // namespace sigtrack::attention

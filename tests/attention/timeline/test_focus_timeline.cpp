// The focus timeline: one segment per attended stream, with the rule that started it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "sigtrack/attention/focus_timeline.hpp"

namespace sigtrack::attention {
namespace {

using MC = v1::MotorCommand;

MC command(std::uint64_t focus, MC::Rule rule, double target, MC::FocusClass cls) {
  MC c;
  c.set_focus_stream_id(focus);
  c.set_rule(rule);
  c.set_target_yaw_deg(target);
  c.set_focus_class(cls);
  c.set_reason(rule_name(rule));
  return c;
}

TEST(FocusTimeline, OneSegmentPerFocus) {
  FocusTimeline t;
  const Nanos s = 1'000'000'000;
  t.add(command(0, MC::RULE_IDLE, 0, MC::FOCUS_CLASS_UNSPECIFIED), 0);
  t.add(command(4, MC::RULE_ACQUIRE, 60, MC::FOCUS_SOUND), s);
  t.add(command(4, MC::RULE_KEEP_WHILE_TURNING, 60, MC::FOCUS_SOUND), 2 * s);
  t.add(command(9, MC::RULE_FOLLOW_ASSOCIATION, 58, MC::FOCUS_ASSOCIATED), 3 * s);
  t.add(command(9, MC::RULE_KEEP, 40, MC::FOCUS_ASSOCIATED), 4 * s);
  ASSERT_EQ(t.segments().size(), 3u);
  EXPECT_EQ(t.changes(), 2u);
  const auto& a = t.segments()[1];
  EXPECT_EQ(a.focus_stream_id, 4u);
  EXPECT_EQ(a.rule, MC::RULE_ACQUIRE);
  EXPECT_EQ(a.start_ns, s);
  EXPECT_EQ(a.end_ns, 2 * s);
  EXPECT_EQ(a.commands, 2u);
  const auto& b = t.segments()[2];
  EXPECT_DOUBLE_EQ(b.start_target_yaw_deg, 58);
  EXPECT_DOUBLE_EQ(b.end_target_yaw_deg, 40);

  std::stringstream out;
  write_timeline_jsonl(out, t.segments());
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(out, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2]["rule"], "follow_association");
  EXPECT_EQ(rows[2]["focus_class"], "associated");
  EXPECT_DOUBLE_EQ(rows[1]["start_s"].get<double>(), 1.0);
  EXPECT_NE(timeline_table(t.segments()).find("stream 9 (associated)"), std::string::npos);
}

}  // namespace
}  // namespace sigtrack::attention

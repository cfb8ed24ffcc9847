// config/attention.yaml: the shipped numbers are the papers' (where they give them), and a bad
// file is an error naming the file, the line and the key.
#include <gtest/gtest.h>

#include "../support/snapshots.hpp"

namespace sigtrack::attention {
namespace {

using namespace testing;
using MC = v1::MotorCommand;

const char* kGood = R"(attention:
  priority: [sound, associated, visual]
  release_priority: [associated, sound, visual]
  focus_hold_ms: 3000
  keep_focus_while_turning: true
  on_target_deg: 5.0
  stall_velocity_deg_s: 2.0
  stall_ms: 500
  same_direction_deg: 10.0
  switch_confirm_ms: 300
  min_dwell_ms: 1000
  target_deadband_deg: 2.0
  min_stream_span_ms: 150
  unobserved_release_ms: 1000
  probe_deg: 15
  probe_max_ms: 4000
)";

AttentionConfig load(const std::string& text) {
  const auto doc = config::ConfigDocument::from_string(text, "attention-test.yaml");
  auto c = load_attention_config(doc.root().section("attention"));
  doc.check_all_keys_used();
  return c;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AttentionConfig, ShippedFileHasThePapersNumbers) {
  const auto c = shipped_config();
  EXPECT_EQ(c.priority, (PriorityOrder{MC::FOCUS_SOUND, MC::FOCUS_ASSOCIATED, MC::FOCUS_VISUAL}));
  // Paper 1 §4.4 step 3 (a), (b), (c).
  EXPECT_EQ(c.release_priority,
            (PriorityOrder{MC::FOCUS_ASSOCIATED, MC::FOCUS_SOUND, MC::FOCUS_VISUAL}));
  EXPECT_DOUBLE_EQ(c.focus_hold_ms, 3000.0);
  EXPECT_TRUE(c.keep_focus_while_turning);
}

TEST(AttentionConfig, ReadsEveryKey) {
  const auto c = load(replaced(replaced(kGood, "stall_ms: 500", "stall_ms: 700"),
                               "priority: [sound, associated, visual]",
                               "priority: [visual, sound, associated]"));
  EXPECT_DOUBLE_EQ(c.stall_ms, 700.0);
  EXPECT_EQ(c.priority[0], MC::FOCUS_VISUAL);
  EXPECT_EQ(c.priority[2], MC::FOCUS_ASSOCIATED);
}

TEST(AttentionConfig, ErrorsNameFileLineAndKey) {
  // Line 2 holds the priority list.
  auto e = error_of(replaced(kGood, "[sound, associated, visual]\n", "[sound, heard, visual]\n"));
  EXPECT_NE(e.find("attention-test.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("attention.priority"), std::string::npos) << e;
  EXPECT_NE(e.find("'heard'"), std::string::npos) << e;
  e = error_of(replaced(kGood, "[associated, sound, visual]", "[sound, sound, visual]"));
  EXPECT_NE(e.find("attention-test.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("twice"), std::string::npos) << e;
  e = error_of(replaced(kGood, "[sound, associated, visual]\n", "[sound, visual]\n"));
  EXPECT_NE(e.find("3 classes"), std::string::npos) << e;
  e = error_of(replaced(kGood, "focus_hold_ms: 3000", "focus_hold_ms: -1"));
  EXPECT_NE(e.find("attention-test.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("attention.focus_hold_ms"), std::string::npos) << e;
  e = error_of(replaced(kGood, "  min_dwell_ms: 1000\n", ""));
  EXPECT_NE(e.find("attention.min_dwell_ms"), std::string::npos) << e;
  e = error_of(replaced(kGood, "probe_deg: 15", "probe_deg: 120"));  // more than a quarter turn
  EXPECT_NE(e.find("attention.probe_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("attention-test.yaml:15"), std::string::npos) << e;
  e = error_of(std::string(kGood) + "  focus_hold_sec: 3\n");  // a typo is not ignored
  EXPECT_NE(e.find("focus_hold_sec"), std::string::npos) << e;
}

}  // namespace
}  // namespace sigtrack::attention

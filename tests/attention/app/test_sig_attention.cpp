// sig-attention as a program (issue 8): batch mode from a hand-built snapshot log and a motor
// log to motor commands and a focus timeline, --help, overrides, and errors that name the place.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"

namespace sigtrack {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using MC = v1::MotorCommand;

constexpr std::int64_t kMs = 1'000'000;

struct Outcome {
  std::optional<int> exit_code;
  std::string out, err;
};

Outcome run(const fs::path& dir, const std::string& tag, const std::vector<std::string>& args) {
  sigtrack::testing::ChildProcess p("sig-attention", args, dir, tag);
  Outcome o;
  o.exit_code = p.wait(60s);  // a hang fails here, far under ctest's timeout
  o.out = p.out();
  o.err = p.err();
  return o;
}

v1::Stream stream(std::uint64_t id, v1::StreamKind kind, double az, std::int64_t t_ns,
                  std::vector<std::uint64_t> members = {}) {
  v1::Stream s;
  s.set_id(id);
  s.set_kind(kind);
  s.set_azimuth_deg(az);
  s.set_state(v1::STREAM_ACTIVE);
  s.set_start_time_ns(0);
  s.set_last_event_time_ns(t_ns);
  for (auto m : members) s.add_member_ids(m);
  return s;
}

// The scene, on association's 100 ms grid: nothing until 1.0 s; A's sound (stream 1) at 80 deg
// from 1.0 s; from 4.0 s A is seen (face 2) and associated (association 10); from 6.0 s B's sound
// (stream 3) at -50 deg. The body (motor log) turns to A at 40 deg/s from 1.0 to 3.0 s.
struct Fixture {
  sigtrack::testing::TempDir dir{"sig-attention"};
  fs::path snapshots = dir / "snapshots.jsonl";
  fs::path motor = dir / "motor.jsonl";
  int count = 0;

  Fixture() {
    auto w = eventlog::open_log_writer(snapshots.string());
    for (int k = 0; k <= 80; ++k, ++count) {  // 0 .. 8 s
      const std::int64_t t = k * 100 * kMs;
      v1::StreamSnapshot s;
      s.mutable_header()->set_node("association");
      s.mutable_header()->set_sequence(static_cast<std::uint64_t>(k + 1));
      s.mutable_header()->set_capture_time_ns(t);
      if (k >= 10) *s.add_streams() = stream(1, v1::STREAM_SOUND, 80, t);
      if (k >= 40) {
        *s.add_streams() = stream(2, v1::STREAM_FACE, 79, t);
        *s.add_streams() = stream(10, v1::STREAM_ASSOCIATION, 79, t, {1, 2});
      }
      if (k >= 60) *s.add_streams() = stream(3, v1::STREAM_SOUND, -50, t);
      eventlog::write_event(*w, t, s);
    }
    w->close();
    auto m = eventlog::open_log_writer(motor.string());
    for (int k = 0; k <= 80; ++k) {
      const double t_s = k * 0.1;
      v1::MotorState st;
      st.mutable_header()->set_node("motor");
      st.mutable_header()->set_sequence(static_cast<std::uint64_t>(k + 1));
      st.mutable_header()->set_capture_time_ns(k * 100 * kMs);
      const bool turning = t_s > 1.0 && t_s < 3.0;
      st.set_body_yaw_deg(t_s <= 1.0 ? 0.0 : std::min(80.0, 40.0 * (t_s - 1.0)));
      st.set_velocity_deg_s(turning ? 40.0 : 0.0);
      st.set_mode(v1::MOTOR_TRACKING);
      eventlog::write_event(*m, k * 100 * kMs, st);
    }
    m->close();
  }
};

std::vector<MC> read_commands(const fs::path& p) {
  std::vector<MC> v;
  auto r = eventlog::open_log_reader(p.string());
  while (auto rec = r->next()) {
    EXPECT_EQ(rec->type, v1::MOTOR_COMMAND);
    MC c;
    EXPECT_TRUE(c.ParseFromString(rec->payload));
    v.push_back(c);
  }
  EXPECT_FALSE(r->error().has_value());
  return v;
}

const MC* first_change_to(const std::vector<MC>& v, std::uint64_t id) {
  for (const auto& c : v)
    if (c.focus_stream_id() == id) return &c;
  return nullptr;
}

TEST(SigAttention, BatchModeCommandsAndTimeline) {
  Fixture f;
  const auto cmds = f.dir / "cmds.jsonl";
  const auto timeline = f.dir / "timeline.jsonl";
  const auto o = run(f.dir.path(), "batch",
                     {"--input", f.snapshots.string(), "--motor-log", f.motor.string(),
                      "--commands-out", cmds.string(), "--timeline-out", timeline.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto v = read_commands(cmds);
  ASSERT_EQ(static_cast<int>(v.size()), f.count);  // one command per snapshot
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_EQ(v[k].header().capture_time_ns(), static_cast<std::int64_t>(k) * 100 * kMs);
    EXPECT_EQ(v[k].header().sequence(), k + 1);
    EXPECT_NE(v[k].rule(), MC::RULE_UNSPECIFIED);
    EXPECT_FALSE(v[k].reason().empty());
  }
  EXPECT_EQ(v[0].rule(), MC::RULE_IDLE);
  // 1.0 s: A's sound is taken at once (nothing else); 80 deg.
  const auto* a = first_change_to(v, 1);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->header().capture_time_ns(), 1000 * kMs);
  EXPECT_EQ(a->rule(), MC::RULE_ACQUIRE);
  EXPECT_DOUBLE_EQ(a->target_yaw_deg(), 80.0);
  // While the motor log turns the body (1.1 .. 2.9 s, > 5 deg to go): step 4.
  EXPECT_EQ(v[15].rule(), MC::RULE_KEEP_WHILE_TURNING) << v[15].reason();
  EXPECT_TRUE(v[15].turning());
  // 4.0 s + 300 ms of confirmation: the association holding A's sound (step 1).
  const auto* as = first_change_to(v, 10);
  ASSERT_NE(as, nullptr);
  EXPECT_EQ(as->header().capture_time_ns(), 4300 * kMs);
  EXPECT_EQ(as->rule(), MC::RULE_FOLLOW_ASSOCIATION);
  EXPECT_EQ(as->previous_focus_stream_id(), 1u);
  // 6.0 s + 300 ms: B's new sound from elsewhere ranks above the associated focus.
  const auto* b = first_change_to(v, 3);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->header().capture_time_ns(), 6300 * kMs);
  EXPECT_EQ(b->rule(), MC::RULE_PRIORITY);
  EXPECT_DOUBLE_EQ(b->target_yaw_deg(), -50.0);
  EXPECT_EQ(b->focus_class(), MC::FOCUS_SOUND);

  // The timeline: nothing, A's sound, A's association, B's sound.
  std::ifstream in(timeline);
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["rule"], "idle");
  EXPECT_EQ(rows[1]["focus_stream_id"], 1);
  EXPECT_EQ(rows[2]["rule"], "follow_association");
  EXPECT_EQ(rows[3]["rule"], "priority");
  EXPECT_DOUBLE_EQ(rows[3]["start_s"].get<double>(), 6.3);
  // The table on stdout and the focus changes in the log (info), with their rules.
  EXPECT_NE(o.out.find("stream 3 (sound)"), std::string::npos) << o.out;
  EXPECT_NE(o.err.find("focus 10 -> 3"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("[priority]"), std::string::npos) << o.err;
}

TEST(SigAttention, OverridesComeFromTheCommandLine) {
  Fixture f;
  const auto cmds = f.dir / "cmds.jsonl";
  const auto o = run(f.dir.path(), "override",
                     {"--input", f.snapshots.string(), "--commands-out", cmds.string(),
                      "--attention.switch_confirm_ms", "0"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto v = read_commands(cmds);
  const auto* as = first_change_to(v, 10);
  ASSERT_NE(as, nullptr);
  EXPECT_EQ(as->header().capture_time_ns(), 4000 * kMs);  // no confirmation wait
}

TEST(SigAttention, HelpAndErrors) {
  sigtrack::testing::TempDir dir{"sig-attention-err"};
  auto o = run(dir.path(), "help", {"--help"});
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_NE(o.out.find("--commands-out"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("--timeline-out"), std::string::npos) << o.out;

  // A bad priority in the config file: file, line and key.
  const auto bad = dir / "bad.yaml";
  {
    std::ifstream in(fs::path(std::getenv("SIGTRACK_SOURCE_DIR")) / "config" / "attention.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const std::string from = "priority: [sound, associated, visual]";
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), "priority: [sound, heard, visual]");
    std::ofstream(bad) << text;
  }
  Fixture f;
  o = run(dir.path(), "bad",
          {"--config", bad.string(), "--input", f.snapshots.string(), "--commands-out",
           (dir / "c.jsonl").string()});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("bad.yaml:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("attention.priority"), std::string::npos) << o.err;

  // Batch mode without an output, and an output without batch mode.
  o = run(dir.path(), "noout", {"--input", f.snapshots.string()});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("--commands-out"), std::string::npos) << o.err;
  o = run(dir.path(), "noin", {"--commands-out", (dir / "c.jsonl").string()});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("--input"), std::string::npos) << o.err;
  // A damaged input is an error naming the file and line.
  const auto damaged = dir / "damaged.jsonl";
  std::ofstream(damaged) << "{\"not\": \"an envelope\"}\n";
  o = run(dir.path(), "damaged",
          {"--input", damaged.string(), "--commands-out", (dir / "c.jsonl").string()});
  EXPECT_NE(o.exit_code, 0);
  EXPECT_NE(o.err.find("damaged.jsonl:1"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace sigtrack

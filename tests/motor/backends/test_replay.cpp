// The replay backend reproduces a recorded yaw sequence.
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/motor/replay_backend.hpp"

namespace sigtrack::motor {
namespace {

constexpr clock::Nanos kMs = clock::kNanosPerMilli;

// A recorded turn: yaw(t) = 30 sin(t) deg, states every 100 ms from 5 s (a recording's time base
// does not start at 0), one ERROR state in the middle and states of another node mixed in.
std::string record(const testing::TempDir& dir, const std::string& name) {
  const auto path = (dir / name).string();
  auto w = eventlog::open_log_writer(path);
  for (int i = 0; i <= 20; ++i) {
    v1::MotorState s;
    const clock::Nanos t = 5'000 * kMs + i * 100 * kMs;
    s.mutable_header()->set_node("motor");
    s.mutable_header()->set_capture_time_ns(t);
    s.set_body_yaw_deg(30.0 * std::sin(i * 0.1));
    s.set_velocity_deg_s(30.0 * std::cos(i * 0.1) * 180.0 / M_PI);
    s.set_mode(i == 10 ? v1::MOTOR_ERROR : v1::MOTOR_TRACKING);
    eventlog::write_event(*w, t, s);
    v1::MotorState other;
    other.mutable_header()->set_node("motor-2");
    other.mutable_header()->set_capture_time_ns(t + 50 * kMs);
    other.set_body_yaw_deg(-99.0);
    eventlog::write_event(*w, t + 50 * kMs, other);
  }
  w->close();
  return path;
}

TEST(ReplayBackend, ReproducesTheRecordedYawSequence) {
  testing::TempDir dir("motor-replay");
  for (const char* name : {"run.jsonl", "run.siglog"}) {
    ReplayBackend b(ReplayConfig{record(dir, name), "motor"}, 1'000 * kMs);
    EXPECT_FALSE(b.drives());
    EXPECT_EQ(b.size(), 20u);  // 21 states of "motor", one of them an error
    for (int i = 0; i <= 20; ++i) {
      if (i == 10) continue;
      const auto s = b.replay(1'000 * kMs + i * 100 * kMs);
      ASSERT_TRUE(s);
      EXPECT_DOUBLE_EQ(s->yaw_deg, 30.0 * std::sin(i * 0.1)) << name << " state " << i;
      EXPECT_FALSE(s->ended);
    }
    // The error state is skipped: at its time, the straight line between its neighbours.
    const auto mid = b.replay(1'000 * kMs + 1'000 * kMs);
    EXPECT_NEAR(mid->yaw_deg, 15.0 * (std::sin(0.9) + std::sin(1.1)), 1e-9);
    // Halfway between two states: linear interpolation.
    const auto half = b.replay(1'000 * kMs + 150 * kMs);
    EXPECT_NEAR(half->yaw_deg, 15.0 * (std::sin(0.1) + std::sin(0.2)), 1e-9);
    // After the last state: stays there, and says it ended.
    const auto after = b.replay(1'000 * kMs + 2'500 * kMs);
    EXPECT_TRUE(after->ended);
    EXPECT_DOUBLE_EQ(after->yaw_deg, 30.0 * std::sin(2.0));
  }
}

TEST(ReplayBackend, ALogWithoutMotorStatesIsAnErrorNamingIt) {
  testing::TempDir dir("motor-replay");
  const auto path = (dir / "empty.jsonl").string();
  eventlog::open_log_writer(path)->close();
  try {
    ReplayBackend b(ReplayConfig{path, ""}, 0);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.jsonl"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sigtrack::motor

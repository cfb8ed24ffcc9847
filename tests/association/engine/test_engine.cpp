// The engine's clock handling: nothing is processed before now - delay; ticks on the sync grid;
// finish() drains the memory; proto events dispatched by type.
#include <gtest/gtest.h>

#include "../support/driver.hpp"

namespace sigtrack::association {
namespace {

using testing::s_to_ns;
using testing::sound;

TEST(Engine, ProcessesOnlyWhatIsOlderThanTheDelay) {
  AssociationEngine e;
  e.add_motor_state(0, 0.0);
  for (int k = 0; k < 10; ++k) e.add(sound(0.03 * k, 0.0));
  std::vector<v1::StreamSnapshot> out;
  e.advance(s_to_ns(0.25), out);  // processed up to 0.05 s: events at 0 and 0.03
  EXPECT_EQ(e.intake().stats().released, 2U);
  EXPECT_EQ(e.intake().pending(), 8U);
  ASSERT_EQ(out.size(), 1U);  // the tick at 0.0
  EXPECT_EQ(out[0].header().capture_time_ns(), 0);
  e.finish(out);
  EXPECT_EQ(e.intake().pending(), 0U);
  EXPECT_EQ(e.intake().stats().released, 10U);
  EXPECT_EQ(out.back().header().capture_time_ns() % s_to_ns(0.1), 0);
}

TEST(Engine, DispatchesProtoEventsByType) {
  AssociationEngine e;
  v1::MotorState m;
  m.mutable_header()->set_capture_time_ns(0);
  m.set_body_yaw_deg(30.0);
  EXPECT_TRUE(e.add(v1::MOTOR_STATE, m));
  v1::SoundEvent s;
  s.mutable_header()->set_capture_time_ns(s_to_ns(0.01));
  s.set_f0_hz(120);
  auto* c = s.add_candidates();
  c->set_azimuth_deg(10.0);
  c->set_belief(1.0);
  EXPECT_TRUE(e.add(v1::SOUND_EVENT, s));
  v1::NodeStatus status;
  EXPECT_FALSE(e.add(v1::NODE_STATUS, status));
  EXPECT_EQ(e.intake().stats().accepted, 1U);
  EXPECT_EQ(e.intake().stats().motor_states, 1U);
}

}  // namespace
}  // namespace sigtrack::association

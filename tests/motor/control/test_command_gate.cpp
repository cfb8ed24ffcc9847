// The command gate: only the attention node; refusals counted and logged at most once a second
// per sender.
#include <gtest/gtest.h>

#include "sigtrack/motor/command_gate.hpp"

namespace sigtrack::motor {
namespace {

constexpr clock::Nanos kSecond = clock::kNanosPerSecond;

TEST(CommandGate, AcceptsOnlyTheAttentionNodeOnItsOwnSubscription) {
  CommandGate g("attention", kSecond);
  EXPECT_TRUE(g.check("attention", "attention", 0).accept);
  EXPECT_FALSE(g.check("face", "face", 0).accept);
  // A peer that claims to be attention in the header but came from face's endpoint.
  EXPECT_FALSE(g.check("face", "attention", 0).accept);
  // Attention's endpoint relaying another node's command.
  EXPECT_FALSE(g.check("attention", "face", 0).accept);
  EXPECT_EQ(g.accepted(), 1u);
  EXPECT_EQ(g.refused(), 3u);
}

TEST(CommandGate, RefusalsAreLoggedAtMostOncePerIntervalPerSender) {
  CommandGate g("attention", kSecond);
  int logged = 0;
  // 100 refusals from face over 0.99 s: one log line (the first).
  for (int i = 0; i < 100; ++i) {
    const auto d = g.check("face", "face", i * 10'000'000LL);
    if (d.log_now) {
      ++logged;
      EXPECT_EQ(d.refused_unlogged, 1u);
      EXPECT_NE(d.sender.find("'face'"), std::string::npos);
    }
  }
  EXPECT_EQ(logged, 1);
  // Another sender is reported on its own.
  EXPECT_TRUE(g.check("viewer", "viewer", 500'000'000LL).log_now);
  // One second after face's first report: the next line counts what was not reported (99 + 1).
  const auto d = g.check("face", "face", kSecond);
  EXPECT_TRUE(d.log_now);
  EXPECT_EQ(d.refused_unlogged, 100u);
  EXPECT_EQ(g.refused(), 102u);
}

}  // namespace
}  // namespace sigtrack::motor

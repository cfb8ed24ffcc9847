// Closed loop: the shipped controller settings (config/motor.yaml) on the shipped simulated body
// (Pololu 37D 50:1 model, noisy 12-bit potentiometer). Issue 9's targets for a 60 deg step:
// settles within 2 % in under 1 s, overshoot under 5 %, no limit violated. The figures are
// printed for the README. Truth is the plant's own yaw, not the potentiometer's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "sigtrack/config/config.hpp"
#include "sigtrack/motor/backend_config.hpp"
#include "sigtrack/motor/control_config.hpp"
#include "sigtrack/motor/controller.hpp"
#include "sigtrack/motor/sim_backend.hpp"

namespace sigtrack::motor {
namespace {

constexpr clock::Nanos kMs = clock::kNanosPerMilli;

std::filesystem::path shipped_config() {
  const char* src = std::getenv("SIGTRACK_SOURCE_DIR");
  if (src == nullptr) throw std::runtime_error("SIGTRACK_SOURCE_DIR is not set (run via ctest)");
  return std::filesystem::path(src) / "config" / "motor.yaml";
}

struct Sample {
  double t_s;
  double yaw_deg;  // plant truth
  double velocity_deg_s;
  double duty;
  bool enabled;
  ControlMode mode;
};

class ClosedLoop {
 public:
  ClosedLoop(double initial_yaw_deg = 0.0) {
    auto doc = config::load_config_file(shipped_config());
    const auto m = doc.root().section("motor");
    loop_ = load_control_config(m);
    auto b = load_backend_config(m);
    b.sim.initial_yaw_deg = initial_yaw_deg;
    sim_ = std::make_unique<SimBackend>(b.sim, loop_.controller.potentiometer, 0);
    controller_ = std::make_unique<PositionController>(loop_.controller);
  }
  const ControlLoopConfig& config() const { return loop_; }
  SimBackend& sim() { return *sim_; }
  PositionController& controller() { return *controller_; }

  // Runs until t_end_s; `each` is called at every period before the step (commands, faults).
  std::vector<Sample> run(double t_end_s, const std::function<void(clock::Nanos)>& each = {}) {
    std::vector<Sample> out;
    const auto period = static_cast<clock::Nanos>(loop_.period_ms * kMs);
    for (; t_ <= static_cast<clock::Nanos>(t_end_s * 1e9); t_ += period) {
      if (each) each(t_);
      const auto& o = controller_->step(sim_->read(t_));
      sim_->write(o.pwm);
      out.push_back({static_cast<double>(t_) / 1e9, sim_->plant().yaw_deg(),
                     sim_->plant().velocity_deg_s(), o.pwm.duty, o.pwm.enabled, o.mode});
    }
    return out;
  }

 private:
  ControlLoopConfig loop_;
  std::unique_ptr<SimBackend> sim_;
  std::unique_ptr<PositionController> controller_;
  clock::Nanos t_ = 0;
};

struct StepFigures {
  double settle_s = -1;  // from the command to the last time outside the 2 % band
  double overshoot_pct = 0;
  double max_yaw_deg = -1e9, min_yaw_deg = 1e9;
  double peak_velocity_deg_s = 0;
};

StepFigures figures(const std::vector<Sample>& s, double t_cmd, double from, double to) {
  StepFigures f;
  const double band = 0.02 * std::fabs(to - from);
  double last_outside = t_cmd;
  for (const auto& x : s) {
    if (x.t_s < t_cmd) continue;
    if (std::fabs(x.yaw_deg - to) > band) last_outside = x.t_s;
    f.max_yaw_deg = std::max(f.max_yaw_deg, x.yaw_deg);
    f.min_yaw_deg = std::min(f.min_yaw_deg, x.yaw_deg);
    f.peak_velocity_deg_s = std::max(f.peak_velocity_deg_s, std::fabs(x.velocity_deg_s));
  }
  f.settle_s = last_outside - t_cmd;
  const double past = to > from ? f.max_yaw_deg - to : to - f.min_yaw_deg;
  f.overshoot_pct = std::max(0.0, past) / std::fabs(to - from) * 100.0;
  return f;
}

// Commands the target every 100 ms (attention's rate), so the watchdog does not hold.
std::function<void(clock::Nanos)> every_100ms(PositionController& pc, double target,
                                              clock::Nanos from = 0) {
  return [&pc, target, from](clock::Nanos t) {
    if (t >= from && (t - from) % (100 * kMs) == 0) pc.command(target, t);
  };
}

void step_case(double from, double to) {
  ClosedLoop cl(from);
  const auto s = cl.run(3.0, every_100ms(cl.controller(), to, 200 * kMs));
  const auto f = figures(s, 0.2, from, to);
  std::printf(
      "[step %+.0f -> %+.0f deg] settle (2 %%) %.3f s, overshoot %.2f %%, peak velocity "
      "%.1f deg/s, yaw range [%.2f, %.2f] deg, final %.2f deg\n",
      from, to, f.settle_s, f.overshoot_pct, f.peak_velocity_deg_s, f.min_yaw_deg, f.max_yaw_deg,
      s.back().yaw_deg);
  EXPECT_LT(f.settle_s, 1.0);
  EXPECT_LT(f.overshoot_pct, 5.0);
  const auto& lim = cl.config().controller.limits;
  EXPECT_LE(f.max_yaw_deg, lim.max_deg);
  EXPECT_GE(f.min_yaw_deg, lim.min_deg);
  // Velocity limit on the real body: the profile's 150 deg/s plus what the PID adds to catch up;
  // 10 % covers the tracking error of a well-tuned loop.
  EXPECT_LE(f.peak_velocity_deg_s, 1.1 * cl.config().controller.profile.max_velocity_deg_s);
}

TEST(StepResponse, SixtyDegreesLeft) { step_case(0.0, 60.0); }
TEST(StepResponse, SixtyDegreesRight) { step_case(0.0, -60.0); }
TEST(StepResponse, SixtyDegreesAcrossTheMiddle) { step_case(30.0, -30.0); }

TEST(StepResponse, ATargetPastTheLimitStopsAtTheLimit) {
  ClosedLoop cl(60.0);
  const auto s = cl.run(3.0, every_100ms(cl.controller(), 150.0));
  const double max_deg = cl.config().controller.limits.max_deg;
  double highest = -1e9;
  for (const auto& x : s) highest = std::max(highest, x.yaw_deg);
  std::printf("[step +60 -> +150 deg, limit %.0f] highest yaw %.3f deg, final %.3f deg\n", max_deg,
              highest, s.back().yaw_deg);
  // The soft limit is the goal: the body may not pass it by more than the 2 % settling band
  // the step tests allow around a goal (1.2 deg would be a violation; allow only the dead band,
  // 0.3 deg, plus one potentiometer count, 0.073 deg).
  EXPECT_LE(highest, max_deg + 0.3 + 0.073);
  EXPECT_NEAR(s.back().yaw_deg, max_deg, 1.0);
}

TEST(StepResponse, ProfileAccelerationIsRespectedByTheBody) {
  ClosedLoop cl;
  const auto s = cl.run(1.5, every_100ms(cl.controller(), 60.0));
  const double a_max = cl.config().controller.profile.max_acceleration_deg_s2;
  // Acceleration of the body over 50 ms windows (10 periods), which averages out the PWM's
  // period-to-period corrections of potentiometer noise (0.1 duty is 190 deg/s^2 for 5 ms); the
  // body may exceed the profile's limit only by what the PID adds to follow it: 25 %.
  double worst = 0;
  for (std::size_t i = 10; i < s.size(); ++i)
    worst = std::max(worst, std::fabs(s[i].velocity_deg_s - s[i - 10].velocity_deg_s) /
                                (s[i].t_s - s[i - 10].t_s));
  std::printf("[step 0 -> 60 deg] peak body acceleration %.0f deg/s^2 (profile limit %.0f)\n",
              worst, a_max);
  EXPECT_LE(worst, 1.25 * a_max);
}

TEST(StepResponse, NoHuntingAtTheTargetDespitePotentiometerNoise) {
  ClosedLoop cl;
  const auto s = cl.run(5.0, every_100ms(cl.controller(), 40.0));
  // From 2 s on (settled long before) the body must rest: PWM 0 in the dead band all the time.
  std::size_t driven = 0, n = 0, sign_changes = 0;
  double prev = 0, lo = 1e9, hi = -1e9;
  for (const auto& x : s) {
    if (x.t_s < 2.0) continue;
    ++n;
    if (x.duty != 0.0) ++driven;
    if (x.duty * prev < 0) ++sign_changes;
    if (x.duty != 0.0) prev = x.duty;
    lo = std::min(lo, x.yaw_deg);
    hi = std::max(hi, x.yaw_deg);
  }
  std::printf(
      "[hold at 40 deg, 3 s] periods with PWM != 0: %zu of %zu, sign changes %zu, yaw "
      "[%.3f, %.3f] deg\n",
      driven, n, sign_changes, lo, hi);
  EXPECT_EQ(driven, 0u);
  EXPECT_EQ(sign_changes, 0u);
  EXPECT_LT(hi - lo, 0.01);  // at rest: the body itself does not move (the noise is the pot's)
  EXPECT_NEAR(lo, 40.0, cl.config().controller.dead_band.exit_deg);
}

TEST(StepResponse, WithoutCommandsTheWatchdogStopsTheTurnAndHolds) {
  ClosedLoop cl;
  // One command only: after 500 ms the body brakes and holds wherever that leaves it.
  const auto s = cl.run(2.5, [&](clock::Nanos t) {
    if (t == 0) cl.controller().command(85.0, t);
  });
  double held_at = 0;
  bool holding = false;
  for (const auto& x : s) {
    if (x.t_s > 0.5 && x.mode == ControlMode::kHolding) holding = true;
    if (x.t_s <= 0.49) {
      EXPECT_NE(x.mode, ControlMode::kHolding) << x.t_s;
    }
    if (x.t_s >= 1.5 && held_at == 0) held_at = x.yaw_deg;
  }
  EXPECT_TRUE(holding);
  // 85 deg takes 0.755 s at the shipped profile: the hold comes first, short of it.
  EXPECT_LT(s.back().yaw_deg, 80.0);
  EXPECT_NEAR(s.back().yaw_deg, held_at, 0.05);  // and it stays there
  std::printf("[85 deg, one command] held at %.2f deg\n", s.back().yaw_deg);
}

TEST(StepResponse, ALostPotentiometerMidTurnCutsThePwmAtOnce) {
  ClosedLoop cl;
  const auto s = cl.run(1.5, [&](clock::Nanos t) {
    if (t % (100 * kMs) == 0) cl.controller().command(60.0, t);
    if (t == 300 * kMs) cl.sim().potentiometer().set_disconnected(true);  // mid-turn
  });
  for (const auto& x : s) {
    if (x.t_s < 0.3 - 1e-9) continue;
    ASSERT_FALSE(x.enabled) << "PWM on at " << x.t_s << " s with the potentiometer lost";
    ASSERT_EQ(x.duty, 0.0);
    ASSERT_EQ(x.mode, ControlMode::kError);
  }
  EXPECT_NE(cl.controller().last().error.find("valid band"), std::string::npos);
  // Unpowered, the body coasts to a stop on friction.
  EXPECT_DOUBLE_EQ(cl.sim().plant().velocity_deg_s(), 0.0);
}

}  // namespace
}  // namespace sigtrack::motor

#pragma once
// A scene in closed loop in one process: the simulator's event level (the shipped
// config/sim-events.yaml noise), the association library (config/association.yaml, keeping the
// sound heard while the body turns, as the simulator's event level hears it cleanly), attention
// (config/attention.yaml) and a first-order plant for the body whose yaw the simulator renders the
// next events with (the real motor node is issue 9's). Header only, for the scenario tests.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sigtrack/association/association_config.hpp"
#include "sigtrack/association/association_engine.hpp"
#include "sigtrack/attention/attention_config.hpp"
#include "sigtrack/attention/focus_controller.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/sim/event_noise.hpp"
#include "sigtrack/sim/events.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/truth.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::closed_loop {

inline std::filesystem::path source_dir() {
  const char* d = std::getenv("SIGTRACK_SOURCE_DIR");
  if (d == nullptr) throw std::runtime_error("SIGTRACK_SOURCE_DIR is not set (run through ctest)");
  return d;
}

// The plant: the body turns towards the commanded yaw as a first-order lag (ours: tau = 0.5 s
// turns 60 deg in about 1.5 s, the open-loop key-frames' pace), within the scene's yaw limits.
inline constexpr double kPlantTau_s = 0.5;
inline constexpr double kMotorCycle_s = 0.1;  // paper 2, Table 2: a motor event every 100 ms

struct Tick {
  double t_s = 0.0;  // the snapshot's time
  attention::FocusDecision d;
  double body_yaw_deg = 0.0;
  std::vector<sim::PersonTruth> people;  // the truth at that time
};

struct Run {
  std::vector<Tick> ticks;
  std::vector<v1::StreamSnapshot> snapshots;  // every snapshot association published
  std::vector<sim::TruthFrame> truth;         // with the body yaw the plant gave
  std::string log;  // every focus change with its rule, for failure messages
};

struct Settings {
  association::AssociationSettings association;
  attention::AttentionConfig attention;
};

// The shipped files, with the sound heard while turning kept: the simulator's event level hears a
// talker as well while the body turns as at rest (the shipped file drops such sounds for
// sig-sound's two ears; types.hpp, sound_motor_noise).
inline Settings shipped_settings() {
  const auto assoc_doc =
      config::ConfigDocument::from_file(source_dir() / "config" / "association.yaml");
  Settings s;
  s.association = association::load_association_settings(assoc_doc.root().section("association"));
  s.association.intake.sound_motor_noise = association::IntakeSettings::MotorNoiseSound::kKeep;
  const auto att_doc =
      config::ConfigDocument::from_file(source_dir() / "config" / "attention.yaml");
  s.attention = attention::load_attention_config(att_doc.root().section("attention"));
  return s;
}

// `seed`: the scene's noise draws (empty: the scene file's own seed).
inline Run run(const std::string& scene_file, const Settings& settings,
               std::optional<std::uint64_t> seed = std::nullopt) {
  sim::SceneOptions so;
  so.check_files = false;  // the event level needs no faces or voices
  so.event_defaults = sim::load_event_noise_file(sim::default_event_noise_file());
  auto scene = sim::load_scene(source_dir() / "config" / "scenes" / scene_file, so);
  if (seed) scene.seed = *seed;
  association::AssociationEngine engine(settings.association);
  attention::FocusController controller(settings.attention);

  Run run;
  auto& truth = run.truth;
  std::set<std::pair<std::string, std::uint64_t>> fed;  // (node, sequence) already delivered
  double yaw = scene.robot.initial_yaw_deg;
  double target = yaw;
  const int steps_per_cycle = static_cast<int>(std::lround(kMotorCycle_s / sim::kTruthStep_s));
  std::vector<v1::StreamSnapshot> snapshots;
  for (int cycle = 0;; ++cycle) {
    // The body over the next cycle, following the last command.
    for (int k = 0; k < steps_per_cycle; ++k) {
      const double t_s = static_cast<double>(truth.size()) * sim::kTruthStep_s;
      if (t_s > scene.duration_s + 1e-9) break;
      truth.push_back(sim::truth_at(scene, t_s, yaw));
      yaw += (target - yaw) * (sim::kTruthStep_s / kPlantTau_s);
      yaw = std::clamp(yaw, scene.robot.yaw_min_deg, scene.robot.yaw_max_deg);
    }
    const double now_s = truth.back().t_s;
    const auto now_ns = static_cast<clock::Nanos>(std::llround(now_s * 1e9));
    // The events captured so far (the simulator is causal and draws per cycle: a longer truth
    // only adds later events), delivered once each when they have arrived.
    auto events = sim::sorted_by_arrival(sim::simulate_events(scene, truth));
    for (const auto& e : events) {
      if (e.arrival_time_ns > now_ns) continue;
      if (!fed.insert({e.header().node(), e.header().sequence()}).second) continue;
      engine.add(wire::type_of(e.proto()), e.proto());
      if (const auto* m = std::get_if<v1::MotorState>(&e.message))
        controller.on_motor_state({m->body_yaw_deg(), m->velocity_deg_s()});
    }
    snapshots.clear();
    engine.advance(now_ns, snapshots);
    for (const auto& snap : snapshots) {
      Tick tick;
      tick.t_s = static_cast<double>(snap.header().capture_time_ns()) / 1e9;
      tick.d = controller.decide(snap, snap.header().capture_time_ns());
      const auto& frame = truth[std::min(
          truth.size() - 1, static_cast<std::size_t>(std::lround(tick.t_s / sim::kTruthStep_s)))];
      tick.body_yaw_deg = frame.body_yaw_deg;
      tick.people = frame.people;
      target = tick.d.target_yaw_deg;
      if (tick.d.changed)
        run.log += fmt::format("{:6.2f} s  body {:6.1f}  focus {} ({}, {:.1f} deg) [{}] {}\n",
                               tick.t_s, tick.body_yaw_deg, tick.d.focus_stream_id,
                               attention::to_string(tick.d.focus_class), tick.d.focus_azimuth_deg,
                               attention::rule_name(tick.d.rule), tick.d.reason);
      run.ticks.push_back(std::move(tick));
      run.snapshots.push_back(snap);
    }
    if (now_s >= scene.duration_s - 1e-9) break;
  }
  return run;
}

}  // namespace sigtrack::closed_loop

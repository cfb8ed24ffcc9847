#include "sigtrack/sim/event_noise.hpp"

#include <fmt/format.h>

#include <cstdlib>

#ifndef SIGTRACK_SOURCE_CONFIG_DIR
#define SIGTRACK_SOURCE_CONFIG_DIR "config"
#endif

namespace sigtrack::sim {

namespace {

using config::Section;

// Generous sanity bounds, not the papers' numbers: they only refuse what cannot be meant.
constexpr double kMaxCycle_ms = 60'000.0;
constexpr double kMaxDelay_ms = 60'000.0;
constexpr double kMaxSigma_deg = 180.0;
constexpr double kMaxRelSigma = 10.0;

// Reads `key` over `value` if present: replaces it, within [min, max].
template <class T>
void over(const Section& s, std::string_view key, T& value, T min, T max) {
  value = s.get_in_range<T>(key, value, min, max);
}
void over(const Section& s, std::string_view key, bool& value) { value = s.get<bool>(key, value); }
void probability(const Section& s, std::string_view key, double& value) {
  over(s, key, value, 0.0, 1.0);
}
void timing(const Section& s, double& cycle_ms, double& delay_ms) {
  // A cycle of 0 would emit forever; cycles below a microsecond are not meant either.
  over(s, "cycle_ms", cycle_ms, 0.001, kMaxCycle_ms);
  over(s, "delay_ms", delay_ms, 0.0, kMaxDelay_ms);
}
// min < max, the error placed at the key that broke it (the later one read wins the blame).
void ordered(const Section& s, std::string_view min_key, double min, std::string_view max_key,
             double max) {
  if (min < max) return;
  const std::string_view at = s.has(max_key) ? max_key : min_key;
  throw s.error(at, fmt::format("{} ({}) must be below {} ({})", min_key, min, max_key, max));
}

void read_sound(const Section& s, SoundNoise& n) {
  over(s, "enabled", n.enabled);
  timing(s, n.cycle_ms, n.delay_ms);
  over(s, "azimuth_sigma_deg", n.azimuth_sigma_deg, 0.0, kMaxSigma_deg);
  over(s, "candidate_step_deg", n.candidate_step_deg, 0.1, 90.0);
  over(s, "candidate_max_deg", n.candidate_max_deg, 1.0, 180.0);
  over(s, "n_best", n.n_best, 1, 360);
  over(s, "belief_width_deg", n.belief_width_deg, 0.1, 180.0);
  over(s, "f0_jitter_rel", n.f0_jitter_rel, 0.0, 1.0);
  over(s, "peak_min_hz", n.peak_min_hz, 1.0, 24'000.0);
  over(s, "peak_max_hz", n.peak_max_hz, 1.0, 24'000.0);
  ordered(s, "peak_min_hz", n.peak_min_hz, "peak_max_hz", n.peak_max_hz);
  over(s, "max_harmonics", n.max_harmonics, 1, 1000);
  over(s, "power_at_1m_db", n.power_at_1m_db, -50.0, 200.0);
  probability(s, "miss_probability", n.miss_probability);
  probability(s, "split_group_probability", n.split_group_probability);
  over(s, "split_power_drop_db", n.split_power_drop_db, 0.0, 200.0);
  over(s, "false_alarm_per_s", n.false_alarm_per_s, 0.0, 1000.0);
  over(s, "false_alarm_f0_min_hz", n.false_alarm_f0_min_hz, 1.0, 24'000.0);
  over(s, "false_alarm_f0_max_hz", n.false_alarm_f0_max_hz, 1.0, 24'000.0);
  ordered(s, "false_alarm_f0_min_hz", n.false_alarm_f0_min_hz, "false_alarm_f0_max_hz",
          n.false_alarm_f0_max_hz);
  over(s, "motor_noise_velocity_deg_s", n.motor_noise_velocity_deg_s, 0.0, 10'000.0);
}

void read_face(const Section& s, FaceNoise& n) {
  over(s, "enabled", n.enabled);
  timing(s, n.cycle_ms, n.delay_ms);
  over(s, "distance_rel_sigma", n.distance_rel_sigma, 0.0, kMaxRelSigma);
  over(s, "azimuth_sigma_deg", n.azimuth_sigma_deg, 0.0, kMaxSigma_deg);
  over(s, "elevation_sigma_deg", n.elevation_sigma_deg, 0.0, kMaxSigma_deg);
  probability(s, "miss_probability", n.miss_probability);
  probability(s, "p_correct", n.p_correct);
  over(s, "n_best", n.n_best, 1, 1000);
  over(s, "box_aspect", n.box_aspect, 0.1, 10.0);
}

void read_speaker(const Section& s, SpeakerNoise& n) {
  over(s, "enabled", n.enabled);
  timing(s, n.cycle_ms, n.delay_ms);
  probability(s, "p_correct", n.p_correct);
  probability(s, "miss_probability", n.miss_probability);
  over(s, "n_best", n.n_best, 1, 1000);
}

void read_stereo(const Section& s, StereoNoise& n) {
  over(s, "enabled", n.enabled);
  timing(s, n.cycle_ms, n.delay_ms);
  over(s, "distance_rel_sigma", n.distance_rel_sigma, 0.0, kMaxRelSigma);
  over(s, "azimuth_sigma_deg", n.azimuth_sigma_deg, 0.0, kMaxSigma_deg);
  over(s, "elevation_sigma_deg", n.elevation_sigma_deg, 0.0, kMaxSigma_deg);
  probability(s, "miss_probability", n.miss_probability);
  over(s, "body_width_m", n.body_width_m, 0.01, 5.0);
}

void read_motor(const Section& s, MotorNoise& n) {
  over(s, "enabled", n.enabled);
  timing(s, n.cycle_ms, n.delay_ms);
  over(s, "yaw_sigma_deg", n.yaw_sigma_deg, 0.0, kMaxSigma_deg);
}

}  // namespace

void read_event_noise(const Section& events, EventNoise& noise) {
  if (auto s = events.optional_section("sound")) read_sound(*s, noise.sound);
  if (auto s = events.optional_section("face")) read_face(*s, noise.face);
  if (auto s = events.optional_section("speaker")) read_speaker(*s, noise.speaker);
  if (auto s = events.optional_section("stereo")) read_stereo(*s, noise.stereo);
  if (auto s = events.optional_section("motor")) read_motor(*s, noise.motor);
  if (auto names = events.optional<std::vector<std::string>>("extra_enrolled_names")) {
    for (std::size_t i = 0; i < names->size(); ++i) {
      if ((*names)[i].empty()) {
        throw events.error_at_element("extra_enrolled_names", i, "an enrolled name is empty");
      }
    }
    noise.extra_enrolled_names = std::move(*names);
  }
}

EventNoise load_event_noise_file(const std::filesystem::path& path, const EventNoise& base) {
  const auto doc = config::ConfigDocument::from_file(path);
  EventNoise noise = base;
  read_event_noise(doc.root().section("events"), noise);
  doc.check_all_keys_used();
  return noise;
}

std::filesystem::path default_event_noise_file() {
  if (const char* env = std::getenv("SIGTRACK_CONFIG_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env) / "sim-events.yaml";
  return std::filesystem::path(SIGTRACK_SOURCE_CONFIG_DIR) / "sim-events.yaml";
}

}  // namespace sigtrack::sim

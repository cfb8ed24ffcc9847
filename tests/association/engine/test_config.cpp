// config/association.yaml: every key read, the shipped numbers equal to the papers' defaults in
// types.hpp, and errors naming the file, line and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "sigtrack/association/association_config.hpp"

namespace sigtrack::association {
namespace {

using ::testing::HasSubstr;

TEST(AssociationConfig, ShippedFileHasThePapersNumbersAndEveryKeyIsRead) {
  const char* src = std::getenv("SIGTRACK_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  auto doc = config::ConfigDocument::from_file(std::string(src) + "/config/association.yaml");
  const auto s = load_association_settings(doc.root().section("association"));
  doc.root().section("node").get<double>("cycle_ms", 0.0);
  doc.root().section("node").get<double>("status_interval_ms", 0.0);
  doc.root().section("node").get("name", "");
  doc.root().section("node").get("deployment", "");
  EXPECT_NO_THROW(doc.check_all_keys_used());
  const AssociationSettings d;
  // The papers' numbers.
  EXPECT_EQ(s.intake.short_term_memory_ms, 2000.0);
  EXPECT_EQ(s.intake.delay_ms, 200.0);
  EXPECT_EQ(s.association.sync_interval_ms, 100.0);
  EXPECT_EQ(s.formation.stream_keepalive_ms, 500.0);
  EXPECT_EQ(s.formation.sound_max_azimuth_diff_deg, 10.0);
  EXPECT_EQ(s.formation.face_max_distance_m, 0.40);
  EXPECT_EQ(s.formation.stereo_max_distance_m, 0.40);
  EXPECT_EQ(s.association.window_ms, 1000.0);
  EXPECT_EQ(s.association.min_close_fraction, 0.5);
  EXPECT_EQ(s.association.face_stereo_max_distance_m, 0.10);
  EXPECT_EQ(s.deassociation.missing_ms, 3000.0);
  EXPECT_EQ(s.deassociation.max_azimuth_diff_deg, 30.0);
  EXPECT_EQ(s.deassociation.diverged_ms, 3000.0);
  // The file and the struct defaults agree on ours too.
  EXPECT_EQ(s.formation.sound_confirm_events, d.formation.sound_confirm_events);
  EXPECT_EQ(s.formation.face_range_tolerance_rel, d.formation.face_range_tolerance_rel);
  EXPECT_EQ(s.formation.duplicate_gate_factor, d.formation.duplicate_gate_factor);
  EXPECT_EQ(s.formation.reliability_age_ms, d.formation.reliability_age_ms);
  EXPECT_EQ(s.formation.position_fit_ms, d.formation.position_fit_ms);
  EXPECT_EQ(s.intake.motor.max_extrapolation_ms, d.intake.motor.max_extrapolation_ms);
  EXPECT_EQ(s.intake.sound_refine_window_deg, d.intake.sound_refine_window_deg);
  EXPECT_EQ(s.association.speaker_follows_live_sound, d.association.speaker_follows_live_sound);
  EXPECT_EQ(s.association.speaker_follows_sound_near_seen_place,
            d.association.speaker_follows_sound_near_seen_place);
  EXPECT_EQ(s.association.live_member_replaces_dormant, d.association.live_member_replaces_dormant);
  EXPECT_EQ(s.formation.face_unknown_matches_any, d.formation.face_unknown_matches_any);
  EXPECT_EQ(s.formation.absorb_tentative_duplicates, d.formation.absorb_tentative_duplicates);
  EXPECT_EQ(s.formation.sound_slope_prior, d.formation.sound_slope_prior);
  EXPECT_EQ(s.formation.speaker_wakes_on_best_name, d.formation.speaker_wakes_on_best_name);
  EXPECT_EQ(s.association.identity_by_place_unheard, d.association.identity_by_place_unheard);
  // One deliberate difference: the library keeps sound events heard while the motor ran, the
  // shipped file (for sig-sound's two ears) drops them (types.hpp, sound_motor_noise).
  using MotorNoiseSound = IntakeSettings::MotorNoiseSound;
  EXPECT_EQ(d.intake.sound_motor_noise, MotorNoiseSound::kKeep);
  EXPECT_EQ(s.intake.sound_motor_noise, MotorNoiseSound::kDrop);
}

// Loading `yaml` (named `file`) fails with a ConfigError naming `place` (file:line) and `key`.
void expect_config_error(const std::string& yaml, const std::string& file, const std::string& place,
                         const std::string& key) {
  auto doc = config::ConfigDocument::from_string(yaml, file);
  try {
    load_association_settings(doc.root().section("association"));
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(place));
    EXPECT_THAT(e.what(), HasSubstr(key));
  }
}

TEST(AssociationConfig, OutOfRangeAndContradictionsNameFileLineAndKey) {
  expect_config_error(
      "association:\n  delay_ms: 200\n  deassociation:\n    max_azimuth_diff_deg: 400\n", "a.yaml",
      "a.yaml:4", "max_azimuth_diff_deg");
  expect_config_error("association:\n  short_term_memory_ms: 1000\n  delay_ms: 1500\n", "b.yaml",
                      "b.yaml:3", "delay_ms");
}

// A boolean `key` of `section`: `false` in a file is read as false (`get` reads it back from the
// settings), and anything but a boolean is an error at its file, line and key.
template <class Get>
void expect_boolean_key(const std::string& section, const std::string& key, Get get) {
  const std::string head = "association:\n  " + section + ":\n    " + key + ": ";
  auto doc = config::ConfigDocument::from_string(head + "false\n", "off.yaml");
  EXPECT_FALSE(get(load_association_settings(doc.root().section("association")))) << key;
  expect_config_error(head + "often\n", "bad.yaml", "bad.yaml:3", key);
}

TEST(AssociationConfig, BooleanRulesAreReadAndMustBeBooleans) {
  expect_boolean_key(
      "association_rules", "speaker_follows_live_sound",
      [](const AssociationSettings& s) { return s.association.speaker_follows_live_sound; });
  expect_boolean_key("association_rules", "speaker_follows_sound_near_seen_place",
                     [](const AssociationSettings& s) {
                       return s.association.speaker_follows_sound_near_seen_place;
                     });
  expect_boolean_key(
      "stream_formation", "absorb_tentative_duplicates",
      [](const AssociationSettings& s) { return s.formation.absorb_tentative_duplicates; });
  expect_boolean_key("stream_formation", "sound_slope_prior",
                     [](const AssociationSettings& s) { return s.formation.sound_slope_prior; });
  expect_boolean_key(
      "stream_formation", "speaker_wakes_on_best_name",
      [](const AssociationSettings& s) { return s.formation.speaker_wakes_on_best_name; });
  expect_boolean_key(
      "association_rules", "identity_by_place_unheard",
      [](const AssociationSettings& s) { return s.association.identity_by_place_unheard; });
}

}  // namespace
}  // namespace sigtrack::association

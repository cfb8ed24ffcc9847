// The localizer's configuration: config/sound.yaml carries the papers' numbers and every key
// under audition.localization is read; mistakes are errors with file:line:key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sigtrack/audition/localization_config.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {
namespace {

std::filesystem::path sound_yaml() {
  const char* src = std::getenv("SIGTRACK_SOURCE_DIR");
  return std::filesystem::path(src != nullptr ? src : ".") / "config" / "sound.yaml";
}

TEST(LocalizationConfig, SoundYamlHasThePapersNumbers) {
  ASSERT_TRUE(std::filesystem::exists(sound_yaml()))
      << sound_yaml() << " (set SIGTRACK_SOURCE_DIR)";
  const auto doc = config::load_config_file(sound_yaml());
  const LocalizationConfig cfg = load_localization_config(doc.root().section("audition"));
  // The shipped choice (config/sound.yaml says why): each group's harmonic steered response on
  // the rigid sphere; the papers' Eq. (1)-(3) and epipolar geometry stay selectable.
  EXPECT_EQ(cfg.method, LocalizationMethod::kHarmonicSrp);
  EXPECT_EQ(cfg.head.kind, HeadModelKind::kSphere);
  EXPECT_EQ(cfg.azimuth.azimuths_deg().size(), 37U);  // every 5 deg in +-90
  EXPECT_EQ(cfg.azimuth.azimuths_deg().front(), -90.0);
  EXPECT_EQ(cfg.azimuth.azimuths_deg().back(), 90.0);
  EXPECT_EQ(cfg.ipd_max_hz, 1500.0);  // paper 2
  EXPECT_EQ(cfg.iid.min_hz, 1500.0);
  EXPECT_EQ(cfg.iid.max_hz, 3000.0);
  EXPECT_EQ(cfg.iid.belief_louder_side, 0.65);
  EXPECT_EQ(cfg.iid.belief_quieter_side, 0.35);
  EXPECT_EQ(cfg.iid.belief_centre, 0.5);
  EXPECT_EQ(cfg.iid.centre_half_width_deg, 30.0);
  EXPECT_EQ(cfg.n_best_directions, 20);
  EXPECT_EQ(cfg.ipd_belief_spread, IpdBeliefSpread::kStandardError);
  EXPECT_EQ(cfg.ipd_weighting, IpdWeighting::kEqual);
  EXPECT_EQ(cfg.head.sofa_path, "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa");
  // Ours (config/sound.yaml says why): the comb and the full band count alike.
  EXPECT_EQ(cfg.harmonic_srp.full_band_weight, 1.0);
  // The front end's keys (peaks, harmonicity) and the node's are read elsewhere; everything this
  // loader owns must have been read.
  for (const std::string& key : doc.unknown_keys()) {
    EXPECT_NE(key.rfind("audition.localization", 0), 0U) << key;
    EXPECT_NE(key.rfind("audition.azimuth", 0), 0U) << key;
    EXPECT_NE(key.rfind("audition.ipd", 0), 0U) << key;
    EXPECT_NE(key.rfind("audition.iid", 0), 0U) << key;
  }
}

TEST(LocalizationConfig, DefaultsAreThePapersWhenSectionsAreAbsent) {
  const auto doc = config::load_config_string("audition: {}\n");
  const LocalizationConfig cfg = load_localization_config(doc.root().section("audition"));
  EXPECT_EQ(cfg.azimuth.step_deg, 5.0);
  EXPECT_EQ(cfg.ipd_max_hz, 1500.0);
  EXPECT_EQ(cfg.n_best_directions, 20);
}

TEST(LocalizationConfig, ReadsEveryChoice) {
  const auto doc = config::load_config_string(
      "audition:\n"
      "  ipd: {max_hz: 1200}\n"
      "  localization:\n"
      "    method: gcc_phat\n"
      "    head_model: sphere\n"
      "    head_radius_m: 0.1\n"
      "    ipd_belief_spread: standard_deviation\n"
      "    ipd_weighting: cross_magnitude\n"
      "    sphere: {source_distance_m: 1.5, frequency_step_hz: 5}\n"
      "    gcc_phat: {min_hz: 100, max_hz: 4000}\n");
  const LocalizationConfig cfg = load_localization_config(doc.root().section("audition"));
  doc.check_all_keys_used();
  EXPECT_EQ(cfg.ipd_max_hz, 1200.0);  // paper 1's limit
  EXPECT_EQ(cfg.method, LocalizationMethod::kGccPhat);
  EXPECT_EQ(cfg.head.kind, HeadModelKind::kSphere);
  EXPECT_EQ(cfg.head.radius_m, 0.1);
  EXPECT_EQ(cfg.ipd_belief_spread, IpdBeliefSpread::kStandardDeviation);
  EXPECT_EQ(cfg.ipd_weighting, IpdWeighting::kCrossMagnitude);
  EXPECT_EQ(cfg.head.sphere_source_distance_m, 1.5);
  EXPECT_EQ(cfg.head.sphere_frequency_step_hz, 5.0);
  EXPECT_EQ(cfg.max_frequency_hz(), 4000.0);
}

TEST(LocalizationConfig, ReadsTheHarmonicSteeredResponse) {
  const auto doc = config::load_config_string(
      "audition:\n"
      "  localization:\n"
      "    method: harmonic_srp\n"
      "    harmonic_srp: {min_hz: 100, max_hz: 3500, weighting: equal, coherence_exponent: 1,\n"
      "                   evidence: peaks, comb_search_bins: 2, comb_lobe_bins: 3,\n"
      "                   comb_skip_foreign_peaks: true, interaural_level: false,\n"
      "                   full_band_weight: 2.5}\n");
  const LocalizationConfig cfg = load_localization_config(doc.root().section("audition"));
  doc.check_all_keys_used();
  EXPECT_EQ(cfg.method, LocalizationMethod::kHarmonicSrp);
  EXPECT_EQ(cfg.harmonic_srp.min_hz, 100.0);
  EXPECT_EQ(cfg.harmonic_srp.max_hz, 3500.0);
  EXPECT_EQ(cfg.harmonic_srp.weighting, SrpWeighting::kEqual);
  EXPECT_EQ(cfg.harmonic_srp.coherence_exponent, 1.0);
  EXPECT_FALSE(cfg.harmonic_srp.comb);
  EXPECT_EQ(cfg.harmonic_srp.comb_search_bins, 2);
  EXPECT_EQ(cfg.harmonic_srp.comb_lobe_bins, 3);
  EXPECT_TRUE(cfg.harmonic_srp.comb_skip_foreign_peaks);
  EXPECT_FALSE(cfg.harmonic_srp.interaural_level);
  EXPECT_EQ(cfg.harmonic_srp.full_band_weight, 2.5);
  EXPECT_EQ(LocalizationConfig{}.harmonic_srp.full_band_weight, 0.0);  // the library: comb alone
  EXPECT_EQ(cfg.max_frequency_hz(), 3500.0);  // the head model's tables must reach it
  const auto bad = config::load_config_string(
      "audition:\n  localization:\n    harmonic_srp: {min_hz: 3000, max_hz: 1000}\n");
  EXPECT_THROW(load_localization_config(bad.root().section("audition")), config::ConfigError);
}

TEST(LocalizationConfig, ReadsTheDirectionClusters) {
  const auto doc = config::load_config_string(
      "audition:\n"
      "  localization:\n"
      "    direction_clusters: {enabled: true, time_constant_ms: 300, min_separation_deg: 25,\n"
      "                         min_share: 0.4, margin: 0.1, max_directions: 2,\n"
      "                         vote_max_hz: 1200, vote_min_power: 0.9}\n");
  const LocalizationConfig cfg = load_localization_config(doc.root().section("audition"));
  doc.check_all_keys_used();
  const DirectionClustersConfig& d = cfg.direction_clusters;
  EXPECT_TRUE(d.enabled);
  EXPECT_EQ(d.time_constant_ms, 300.0);
  EXPECT_EQ(d.min_separation_deg, 25.0);
  EXPECT_EQ(d.min_share, 0.4);
  EXPECT_EQ(d.margin, 0.1);
  EXPECT_EQ(d.max_directions, 2);
  EXPECT_EQ(d.vote_max_hz, 1200.0);
  EXPECT_EQ(d.vote_min_power, 0.9);
  EXPECT_FALSE(DirectionClustersConfig{}.enabled);  // a library user asks for it
  const auto bad = config::load_config_string(
      "audition:\n  localization:\n    direction_clusters: {min_share: 1.5}\n");
  EXPECT_THROW(load_localization_config(bad.root().section("audition")), config::ConfigError);
}

// Runs the loader and the unknown-key check on `yaml`; returns the error.
config::ConfigError error_of(const std::string& yaml) {
  try {
    const auto doc = config::load_config_string(yaml, "sound.yaml");
    load_localization_config(doc.root().section("audition"));
    doc.check_all_keys_used();
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return config::ConfigError("", 0, 0, "", "");
}

TEST(LocalizationConfig, MistakesNameFileLineAndKey) {
  auto e = error_of("audition:\n  localization:\n    head_modle: sphere\n");
  EXPECT_EQ(e.file(), "sound.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "audition.localization.head_modle");

  e = error_of("audition:\n  localization:\n    method: music\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "audition.localization.method");

  e = error_of("audition:\n  azimuth: {min_deg: -90, max_deg: 90, step_deg: 7}\n");
  EXPECT_EQ(e.key(), "audition.azimuth.step_deg");

  e = error_of("audition:\n  localization:\n    head_model: calibration\n");
  EXPECT_EQ(e.key(), "audition.localization.head_model");
  EXPECT_NE(e.detail().find("calibration.path"), std::string::npos) << e.what();

  e = error_of("audition:\n  localization:\n    sphere: {source_distance_m: 0.05}\n");
  EXPECT_EQ(e.key(), "audition.localization.sphere.source_distance_m");

  e = error_of("audition:\n  localization:\n    sofa: {fft_size: 1000}\n");
  EXPECT_EQ(e.key(), "audition.localization.sofa.fft_size");

  e = error_of("audition:\n  localization:\n    harmonic_srp: {full_band_weight: -1}\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "audition.localization.harmonic_srp.full_band_weight");

  e = error_of("audition:\n  iid: {min_hz: 3000, max_hz: 1500}\n");
  EXPECT_EQ(e.key(), "audition.iid.max_hz");
}

}  // namespace
}  // namespace sigtrack::audition

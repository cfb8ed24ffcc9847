// The harmonics part's configuration: the paper's tolerance from config/sound.yaml, the block
// proposed for it, and errors at the offending key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sigtrack/audition/harmonics_config.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {
namespace {

using config::ConfigDocument;
using config::ConfigError;

// The block of audition keys this part reads besides harmonicity_tolerance and peaks.min_hz
// (kept in step with the report to the lead, who adds it to config/sound.yaml).
constexpr const char* kProposedBlock = R"(
audition:
  peaks:
    min_hz: 90
    max_hz: 3000
  harmonicity_tolerance: 0.06
  harmonics:
    f0_min_hz: 80
    f0_max_hz: 400
    min_harmonics: 3
    max_harmonic_number: 40
    max_subharmonic: 3
    missing_harmonic_penalty: 0.5
    masked_slots_not_missing: false
    prior_bonus: 1.0
    prior_tolerance: 0.15
    min_score: 2.0
    max_lowest_harmonic: 3
    min_f0_separation: 0.15
    max_groups: 4
    max_f0s_per_direction: 2
    f0_candidates: peaks
    salience:
      alpha_hz: 27
      beta_hz: 320
      whitening_nu: 0.33
      cancellation: 0.89
      polyphony_gamma: 0.70
      tau_step_samples: 0.5
  tracks:
    continuity_tolerance: 0.15
    max_gap_frames: 2
    evidence_window_ms: 240
  voicing:
    min_track_frames: 3
    min_snr_db: 12
    onset_min_rise_db: 3
    onset_frames: 3
    hold_back_ms: 100
  separation:
    half_width_bins: 2
)";

TEST(HarmonicsConfig, TheProposedBlockHoldsTheDefaultsAndEveryKeyIsRead) {
  auto doc = ConfigDocument::from_string(kProposedBlock, "proposed.yaml");
  const HarmonicsConfig c = load_harmonics_config(doc.root().section("audition"));
  EXPECT_NO_THROW(doc.check_all_keys_used());
  const HarmonicsConfig d;
  const GroupingConfig& g = c.grouping;
  EXPECT_EQ(g.harmonicity_tolerance, d.grouping.harmonicity_tolerance);
  EXPECT_EQ(g.band_min_hz, d.grouping.band_min_hz);
  EXPECT_EQ(g.f0_min_hz, d.grouping.f0_min_hz);
  EXPECT_EQ(g.f0_max_hz, d.grouping.f0_max_hz);
  EXPECT_EQ(g.min_harmonics, d.grouping.min_harmonics);
  EXPECT_EQ(g.max_harmonic_number, d.grouping.max_harmonic_number);
  EXPECT_EQ(g.max_subharmonic, d.grouping.max_subharmonic);
  EXPECT_EQ(g.missing_harmonic_penalty, d.grouping.missing_harmonic_penalty);
  EXPECT_EQ(g.masked_slots_not_missing, d.grouping.masked_slots_not_missing);
  EXPECT_EQ(g.prior_bonus, d.grouping.prior_bonus);
  EXPECT_EQ(g.prior_tolerance, d.grouping.prior_tolerance);
  EXPECT_EQ(g.min_score, d.grouping.min_score);
  EXPECT_EQ(g.max_lowest_harmonic, d.grouping.max_lowest_harmonic);
  EXPECT_EQ(g.min_f0_separation, d.grouping.min_f0_separation);
  EXPECT_EQ(g.max_groups, d.grouping.max_groups);
  EXPECT_EQ(g.max_f0s_per_direction, d.grouping.max_f0s_per_direction);
  EXPECT_EQ(g.band_max_hz, d.grouping.band_max_hz);
  EXPECT_EQ(g.f0_candidates, d.grouping.f0_candidates);
  EXPECT_EQ(g.salience.alpha_hz, d.grouping.salience.alpha_hz);
  EXPECT_EQ(g.salience.beta_hz, d.grouping.salience.beta_hz);
  EXPECT_EQ(g.salience.whitening_nu, d.grouping.salience.whitening_nu);
  EXPECT_EQ(g.salience.cancellation, d.grouping.salience.cancellation);
  EXPECT_EQ(g.salience.polyphony_gamma, d.grouping.salience.polyphony_gamma);
  EXPECT_EQ(g.salience.tau_step_samples, d.grouping.salience.tau_step_samples);
  EXPECT_EQ(c.tracking.continuity_tolerance, d.tracking.continuity_tolerance);
  EXPECT_EQ(c.tracking.max_gap_frames, d.tracking.max_gap_frames);
  EXPECT_EQ(c.tracking.evidence_window_ms, d.tracking.evidence_window_ms);
  EXPECT_EQ(c.voicing.min_track_frames, d.voicing.min_track_frames);
  EXPECT_EQ(c.voicing.min_snr_db, d.voicing.min_snr_db);
  EXPECT_EQ(c.voicing.onset_min_rise_db, d.voicing.onset_min_rise_db);
  EXPECT_EQ(c.voicing.onset_frames, d.voicing.onset_frames);
  EXPECT_EQ(c.voicing.hold_back_ms, d.voicing.hold_back_ms);
  EXPECT_EQ(c.separation.half_width_bins, d.separation.half_width_bins);
}

TEST(HarmonicsConfig, ReadsThePapersToleranceFromTheProjectsSoundYaml) {
  const char* source = std::getenv("SIGTRACK_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "SIGTRACK_SOURCE_DIR is not set (ctest sets it)";
  auto doc = config::load_config_file(std::filesystem::path(source) / "config" / "sound.yaml");
  const HarmonicsConfig c = load_harmonics_config(doc.root().section("audition"));
  EXPECT_EQ(c.grouping.harmonicity_tolerance, 0.06);  // both papers
  EXPECT_EQ(c.grouping.band_min_hz, 90.0);
  // The shipped grouping takes its F0 candidates from the multi-F0 estimator first.
  EXPECT_EQ(c.grouping.f0_candidates, F0Candidates::kSalience);
}

ConfigError error_of(const std::string& yaml) {
  auto doc = ConfigDocument::from_string(yaml, "bad.yaml");
  try {
    load_harmonics_config(doc.root().section("audition"));
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ConfigError("", 0, 0, "", "");
}

TEST(HarmonicsConfig, BadValuesAreErrorsAtTheirKey) {
  EXPECT_EQ(error_of("audition:\n  harmonicity_tolerance: 0.7\n").key(),
            "audition.harmonicity_tolerance");
  EXPECT_EQ(error_of("audition:\n  harmonics:\n    f0_min_hz: 300\n    f0_max_hz: 200\n").key(),
            "audition.harmonics.f0_max_hz");
  EXPECT_EQ(error_of("audition:\n  harmonics:\n    min_harmonics: 0\n").key(),
            "audition.harmonics.min_harmonics");
  EXPECT_EQ(error_of("audition:\n  tracks:\n    continuity_tolerance: 1.5\n").key(),
            "audition.tracks.continuity_tolerance");
  EXPECT_EQ(error_of("audition:\n  voicing:\n    min_track_frames: 0\n").key(),
            "audition.voicing.min_track_frames");
  EXPECT_EQ(error_of("audition:\n  voicing:\n    hold_back_ms: -30\n").key(),
            "audition.voicing.hold_back_ms");
  EXPECT_EQ(error_of("audition:\n  separation:\n    half_width_bins: -1\n").key(),
            "audition.separation.half_width_bins");
  EXPECT_EQ(
      error_of("audition:\n  peaks:\n    max_hz: 300\n  harmonics:\n    f0_max_hz: 400\n").key(),
      "audition.harmonics.f0_max_hz");
  EXPECT_EQ(error_of("audition:\n  harmonics:\n    f0_candidates: combs\n").key(),
            "audition.harmonics.f0_candidates");
  EXPECT_EQ(error_of("audition:\n  harmonics:\n    salience:\n      cancellation: 1.5\n").key(),
            "audition.harmonics.salience.cancellation");
  EXPECT_EQ(error_of("audition:\n  harmonics:\n    max_f0s_per_direction: 0\n").key(),
            "audition.harmonics.max_f0s_per_direction");
}

TEST(HarmonicsConfig, StructsBuiltInCodeAreValidatedToo) {
  HarmonicsConfig c;
  c.tracking.evidence_window_ms = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = HarmonicsConfig{};
  c.grouping.max_harmonic_number = 2;  // below min_harmonics = 3
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = HarmonicsConfig{};
  c.grouping.salience.tau_step_samples = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = HarmonicsConfig{};
  c.grouping.max_f0s_per_direction = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace sigtrack::audition

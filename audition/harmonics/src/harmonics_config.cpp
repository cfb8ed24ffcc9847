#include "sigtrack/audition/harmonics_config.hpp"

#include <stdexcept>
#include <string>

namespace sigtrack::audition {
namespace {

void check(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("audition harmonics config: " + field + " " + what);
}

}  // namespace

void validate(const HarmonicsConfig& c) {
  const GroupingConfig& g = c.grouping;
  check(g.harmonicity_tolerance > 0.0 && g.harmonicity_tolerance < 0.5, "harmonicity_tolerance",
        "must be in (0, 0.5)");
  check(g.f0_min_hz > 0.0 && g.f0_min_hz < g.f0_max_hz, "harmonics.f0_min_hz",
        "must be > 0 and below harmonics.f0_max_hz");
  check(g.min_harmonics >= 1, "harmonics.min_harmonics", "must be >= 1");
  check(g.max_harmonic_number >= g.min_harmonics && g.max_harmonic_number <= 1000,
        "harmonics.max_harmonic_number", "must be in [min_harmonics, 1000]");
  check(g.max_subharmonic >= 1 && g.max_subharmonic <= 16, "harmonics.max_subharmonic",
        "must be in [1, 16]");
  check(g.missing_harmonic_penalty >= 0.0, "harmonics.missing_harmonic_penalty", "must be >= 0");
  check(g.prior_bonus >= 0.0, "harmonics.prior_bonus", "must be >= 0");
  check(g.prior_tolerance >= 0.0 && g.prior_tolerance < 1.0, "harmonics.prior_tolerance",
        "must be in [0, 1)");
  check(g.max_lowest_harmonic >= 1, "harmonics.max_lowest_harmonic", "must be >= 1");
  check(g.min_f0_separation >= 0.0 && g.min_f0_separation < 1.0, "harmonics.min_f0_separation",
        "must be in [0, 1)");
  check(g.max_groups >= 0, "harmonics.max_groups", "must be >= 0");
  check(g.max_f0s_per_direction >= 1, "harmonics.max_f0s_per_direction", "must be >= 1");
  check(g.band_min_hz >= 0.0, "peaks.min_hz", "must be >= 0");
  check(g.band_max_hz > g.f0_max_hz, "peaks.max_hz", "must be above harmonics.f0_max_hz");
  validate(g.salience);
  const TrackingConfig& t = c.tracking;
  check(t.continuity_tolerance > 0.0 && t.continuity_tolerance < 1.0, "tracks.continuity_tolerance",
        "must be in (0, 1)");
  check(t.max_gap_frames >= 0, "tracks.max_gap_frames", "must be >= 0");
  check(t.evidence_window_ms > 0.0, "tracks.evidence_window_ms", "must be > 0");
  const VoicingConfig& v = c.voicing;
  check(v.min_track_frames >= 1, "voicing.min_track_frames", "must be >= 1");
  check(v.onset_frames >= 1, "voicing.onset_frames", "must be >= 1");
  check(v.hold_back_ms >= 0.0, "voicing.hold_back_ms", "must be >= 0");
  check(c.separation.half_width_bins >= 0 && c.separation.half_width_bins <= 64,
        "separation.half_width_bins", "must be in [0, 64]");
}

HarmonicsConfig load_harmonics_config(const config::Section& audition) {
  HarmonicsConfig c;
  GroupingConfig& g = c.grouping;
  g.harmonicity_tolerance =
      audition.get_in_range<double>("harmonicity_tolerance", g.harmonicity_tolerance, 1e-6, 0.499);
  if (const auto s = audition.optional_section("peaks")) {
    g.band_min_hz = s->get_in_range<double>("min_hz", g.band_min_hz, 0.0, 1e6);
    g.band_max_hz = s->get_in_range<double>("max_hz", g.band_max_hz, 0.0, 1e6);
  }
  if (const auto s = audition.optional_section("harmonics")) {
    g.f0_min_hz = s->get_in_range<double>("f0_min_hz", g.f0_min_hz, 1.0, 10'000.0);
    g.f0_max_hz = s->get_in_range<double>("f0_max_hz", g.f0_max_hz, 1.0, 10'000.0);
    if (!(g.f0_min_hz < g.f0_max_hz)) throw s->error("f0_max_hz", "must be above f0_min_hz");
    if (!(g.f0_max_hz < g.band_max_hz)) {
      throw s->error("f0_max_hz", "must be below peaks.max_hz (" + std::to_string(g.band_max_hz) +
                                      " Hz): a voice's harmonics must lie in the band");
    }
    g.min_harmonics = s->get_in_range<int>("min_harmonics", g.min_harmonics, 1, 100);
    g.max_harmonic_number =
        s->get_in_range<int>("max_harmonic_number", g.max_harmonic_number, 1, 1000);
    if (g.max_harmonic_number < g.min_harmonics) {
      throw s->error("max_harmonic_number", "must be at least min_harmonics");
    }
    g.max_subharmonic = s->get_in_range<int>("max_subharmonic", g.max_subharmonic, 1, 16);
    g.missing_harmonic_penalty =
        s->get_in_range<double>("missing_harmonic_penalty", g.missing_harmonic_penalty, 0.0, 100.0);
    g.masked_slots_not_missing = s->get("masked_slots_not_missing", g.masked_slots_not_missing);
    g.prior_bonus = s->get_in_range<double>("prior_bonus", g.prior_bonus, 0.0, 100.0);
    g.prior_tolerance = s->get_in_range<double>("prior_tolerance", g.prior_tolerance, 0.0, 0.999);
    g.min_score = s->get_in_range<double>("min_score", g.min_score, -1000.0, 1000.0);
    g.max_lowest_harmonic =
        s->get_in_range<int>("max_lowest_harmonic", g.max_lowest_harmonic, 1, 1000);
    g.min_f0_separation =
        s->get_in_range<double>("min_f0_separation", g.min_f0_separation, 0.0, 0.999);
    g.max_groups = s->get_in_range<int>("max_groups", g.max_groups, 0, 64);
    g.max_f0s_per_direction =
        s->get_in_range<int>("max_f0s_per_direction", g.max_f0s_per_direction, 1, 64);
    g.f0_candidates = s->get_choice("f0_candidates", "peaks", {"peaks", "salience"}) == "salience"
                          ? F0Candidates::kSalience
                          : F0Candidates::kPeaks;
    if (const auto sal = s->optional_section("salience")) {
      SalienceConfig& k = g.salience;
      k.alpha_hz = sal->get_in_range<double>("alpha_hz", k.alpha_hz, 0.0, 10'000.0);
      k.beta_hz = sal->get_in_range<double>("beta_hz", k.beta_hz, 1e-3, 100'000.0);
      k.whitening_nu = sal->get_in_range<double>("whitening_nu", k.whitening_nu, 0.0, 1.0);
      k.cancellation = sal->get_in_range<double>("cancellation", k.cancellation, 0.0, 1.0);
      k.polyphony_gamma = sal->get_in_range<double>("polyphony_gamma", k.polyphony_gamma, 0.0, 1.0);
      k.tau_step_samples =
          sal->get_in_range<double>("tau_step_samples", k.tau_step_samples, 1e-3, 4.0);
    }
  }
  if (const auto s = audition.optional_section("tracks")) {
    TrackingConfig& t = c.tracking;
    t.continuity_tolerance =
        s->get_in_range<double>("continuity_tolerance", t.continuity_tolerance, 1e-6, 0.999);
    t.max_gap_frames = s->get_in_range<int>("max_gap_frames", t.max_gap_frames, 0, 1000);
    t.evidence_window_ms =
        s->get_in_range<double>("evidence_window_ms", t.evidence_window_ms, 1.0, 60'000.0);
  }
  if (const auto s = audition.optional_section("voicing")) {
    VoicingConfig& v = c.voicing;
    v.min_track_frames = s->get_in_range<int>("min_track_frames", v.min_track_frames, 1, 1000);
    v.min_snr_db = s->get_in_range<double>("min_snr_db", v.min_snr_db, -100.0, 200.0);
    v.onset_min_rise_db =
        s->get_in_range<double>("onset_min_rise_db", v.onset_min_rise_db, -200.0, 200.0);
    v.onset_frames = s->get_in_range<int>("onset_frames", v.onset_frames, 1, 1000);
    v.hold_back_ms = s->get_in_range<double>("hold_back_ms", v.hold_back_ms, 0.0, 1e4);
  }
  if (const auto s = audition.optional_section("separation")) {
    c.separation.half_width_bins =
        s->get_in_range<int>("half_width_bins", c.separation.half_width_bins, 0, 64);
  }
  validate(c);
  return c;
}

}  // namespace sigtrack::audition

#include "sigtrack/audition/localization_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sigtrack::audition {
namespace {

// A grid spacing "fits" a range when (max - min) / step is an integer to this relative precision
// (the values are written in decimal in a YAML file).
constexpr double kGridFitTolerance = 1e-9;
// The sphere's IPD is unwrapped along frequency: a step must change it by less than pi, i.e.
// step < 1 / (2 ITD); 100 Hz allows ITDs up to 5 ms (a head of about 1 m).
constexpr double kMaxTableStep_hz = 100.0;

LocalizationMethod read_method(const config::Section& s) {
  const std::string m = s.get_choice("method", "paper", {"paper", "gcc_phat", "harmonic_srp"});
  if (m == "gcc_phat") return LocalizationMethod::kGccPhat;
  if (m == "harmonic_srp") return LocalizationMethod::kHarmonicSrp;
  return LocalizationMethod::kPaper;
}

HeadModelKind read_head_kind(const config::Section& s) {
  const std::string m = s.get_choice("head_model", "epipolar",
                                     {"epipolar", "free_field", "sphere", "sofa", "calibration"});
  if (m == "free_field") return HeadModelKind::kFreeField;
  if (m == "sphere") return HeadModelKind::kSphere;
  if (m == "sofa") return HeadModelKind::kSofa;
  if (m == "calibration") return HeadModelKind::kCalibration;
  return HeadModelKind::kEpipolar;
}

void read_azimuth(const config::Section& audition, AzimuthGridConfig& grid) {
  const auto s = audition.optional_section("azimuth");
  if (!s) return;
  grid.min_deg = s->get_in_range<double>("min_deg", grid.min_deg, -180.0, 180.0);
  grid.max_deg = s->get_in_range<double>("max_deg", grid.max_deg, -180.0, 180.0);
  grid.step_deg = s->get_in_range<double>("step_deg", grid.step_deg, 0.01, 180.0);
  if (!(grid.max_deg > grid.min_deg)) {
    throw s->error("max_deg",
                   "must be greater than min_deg (" + std::to_string(grid.min_deg) + ")");
  }
  const double steps = (grid.max_deg - grid.min_deg) / grid.step_deg;
  if (std::abs(steps - std::round(steps)) > kGridFitTolerance * std::max(1.0, steps)) {
    throw s->error("step_deg", "must divide max_deg - min_deg into whole steps");
  }
}

void read_iid(const config::Section& audition, IidBeliefConfig& iid) {
  const auto s = audition.optional_section("iid");
  if (!s) return;
  iid.min_hz = s->get_in_range<double>("min_hz", iid.min_hz, 0.0, 1e5);
  iid.max_hz = s->get_in_range<double>("max_hz", iid.max_hz, 0.0, 1e5);
  if (!(iid.max_hz > iid.min_hz)) throw s->error("max_hz", "must be greater than min_hz");
  iid.centre_half_width_deg =
      s->get_in_range<double>("centre_half_width_deg", iid.centre_half_width_deg, 0.0, 180.0);
  iid.belief_centre = s->get_in_range<double>("belief_centre", iid.belief_centre, 0.0, 1.0);
  iid.belief_louder_side =
      s->get_in_range<double>("belief_louder_side", iid.belief_louder_side, 0.0, 1.0);
  iid.belief_quieter_side =
      s->get_in_range<double>("belief_quieter_side", iid.belief_quieter_side, 0.0, 1.0);
}

void read_head(const config::Section& loc, HeadModelConfig& head) {
  head.kind = read_head_kind(loc);
  head.radius_m = loc.get_in_range<double>("head_radius_m", head.radius_m, 0.01, 1.0);
  head.speed_of_sound_m_s =
      loc.get_in_range<double>("speed_of_sound_m_s", head.speed_of_sound_m_s, 100.0, 2000.0);
  head.microphone_distance_m =
      loc.get_in_range<double>("microphone_distance_m", head.microphone_distance_m, 0.01, 2.0);
  if (const auto sphere = loc.optional_section("sphere")) {
    head.sphere_source_distance_m = sphere->get_in_range<double>(
        "source_distance_m", head.sphere_source_distance_m, 0.0, 1000.0);
    // The series converges slowly for a source near the surface (terms fall as (a/r)^m).
    if (head.sphere_source_distance_m != 0.0 &&
        head.sphere_source_distance_m < 1.1 * head.radius_m) {
      throw sphere->error("source_distance_m",
                          "must be 0 (a plane wave) or at least 1.1 x head_radius_m (" +
                              std::to_string(1.1 * head.radius_m) + " m)");
    }
    head.sphere_frequency_step_hz = sphere->get_in_range<double>(
        "frequency_step_hz", head.sphere_frequency_step_hz, 0.1, kMaxTableStep_hz);
  }
  if (const auto sofa = loc.optional_section("sofa")) {
    if (auto p = sofa->optional_path("path")) head.sofa_path = *p;
    head.sofa_elevation_deg =
        sofa->get_in_range<double>("elevation_deg", head.sofa_elevation_deg, -90.0, 90.0);
    head.sofa_fft_size = sofa->get_in_range<int>("fft_size", head.sofa_fft_size, 64, 1 << 20);
    if ((head.sofa_fft_size & (head.sofa_fft_size - 1)) != 0) {
      throw sofa->error("fft_size", "must be a power of two");
    }
  }
  if (const auto cal = loc.optional_section("calibration")) {
    if (auto p = cal->optional_path("path")) head.calibration_path = *p;
  }
  if (head.kind == HeadModelKind::kCalibration && head.calibration_path.empty()) {
    throw loc.error("head_model",
                    "'calibration' needs audition.localization.calibration.path (a table written "
                    "by a calibration tool)");
  }
}

}  // namespace

std::vector<double> AzimuthGridConfig::azimuths_deg() const {
  const auto n = static_cast<int>(std::lround((max_deg - min_deg) / step_deg)) + 1;
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) out.push_back(min_deg + step_deg * i);
  return out;
}

double LocalizationConfig::max_frequency_hz() const {
  return std::max({ipd_max_hz, iid.max_hz, gcc_phat_max_hz, harmonic_srp.max_hz});
}

LocalizationConfig load_localization_config(const config::Section& audition) {
  LocalizationConfig cfg;
  cfg.head.sample_rate_hz =
      audition.get_in_range<int>("sample_rate_hz", cfg.head.sample_rate_hz, 8000, 384000);
  read_azimuth(audition, cfg.azimuth);
  if (const auto ipd = audition.optional_section("ipd")) {
    cfg.ipd_max_hz = ipd->get_in_range<double>("max_hz", cfg.ipd_max_hz, 1.0, 1e5);
  }
  read_iid(audition, cfg.iid);
  cfg.n_best_directions =
      audition.get_in_range<int>("n_best_directions", cfg.n_best_directions, 1, 100000);
  if (const auto loc = audition.optional_section("localization")) {
    cfg.method = read_method(*loc);
    read_head(*loc, cfg.head);
    cfg.ipd_belief_spread =
        loc->get_choice("ipd_belief_spread", "standard_error",
                        {"standard_error", "standard_deviation"}) == "standard_error"
            ? IpdBeliefSpread::kStandardError
            : IpdBeliefSpread::kStandardDeviation;
    cfg.ipd_weighting =
        loc->get_choice("ipd_weighting", "equal", {"equal", "cross_magnitude"}) == "equal"
            ? IpdWeighting::kEqual
            : IpdWeighting::kCrossMagnitude;
    if (const auto gcc = loc->optional_section("gcc_phat")) {
      cfg.gcc_phat_min_hz = gcc->get_in_range<double>("min_hz", cfg.gcc_phat_min_hz, 0.0, 1e5);
      cfg.gcc_phat_max_hz = gcc->get_in_range<double>("max_hz", cfg.gcc_phat_max_hz, 0.0, 1e5);
      if (!(cfg.gcc_phat_max_hz > cfg.gcc_phat_min_hz)) {
        throw gcc->error("max_hz", "must be greater than min_hz");
      }
    }
    if (const auto dc = loc->optional_section("direction_clusters")) {
      auto& d = cfg.direction_clusters;
      d.enabled = dc->get<bool>("enabled", d.enabled);
      d.time_constant_ms =
          dc->get_in_range<double>("time_constant_ms", d.time_constant_ms, 1.0, 1e5);
      d.min_separation_deg =
          dc->get_in_range<double>("min_separation_deg", d.min_separation_deg, 0.0, 180.0);
      d.min_share = dc->get_in_range<double>("min_share", d.min_share, 0.0, 1.0);
      d.margin = dc->get_in_range<double>("margin", d.margin, 0.0, 2.0);
      d.max_directions = dc->get_in_range<int>("max_directions", d.max_directions, 1, 8);
      d.vote_max_hz = dc->get_in_range<double>("vote_max_hz", d.vote_max_hz, 1.0, 1e5);
      d.vote_min_power = dc->get_in_range<double>("vote_min_power", d.vote_min_power, -1.0, 1.0);
    }
    if (const auto srp = loc->optional_section("harmonic_srp")) {
      auto& h = cfg.harmonic_srp;
      h.min_hz = srp->get_in_range<double>("min_hz", h.min_hz, 0.0, 1e5);
      h.max_hz = srp->get_in_range<double>("max_hz", h.max_hz, 0.0, 1e5);
      if (!(h.max_hz > h.min_hz)) throw srp->error("max_hz", "must be greater than min_hz");
      h.weighting = srp->get_choice("weighting", "coherence", {"coherence", "equal"}) == "equal"
                        ? SrpWeighting::kEqual
                        : SrpWeighting::kCoherence;
      h.coherence_exponent =
          srp->get_in_range<double>("coherence_exponent", h.coherence_exponent, 0.0, 16.0);
      h.comb = srp->get_choice("evidence", "comb", {"comb", "peaks"}) == "comb";
      h.comb_search_bins = srp->get_in_range<int>("comb_search_bins", h.comb_search_bins, 0, 16);
      h.comb_lobe_bins = srp->get_in_range<int>("comb_lobe_bins", h.comb_lobe_bins, 0, 16);
      h.comb_skip_foreign_peaks =
          srp->get<bool>("comb_skip_foreign_peaks", h.comb_skip_foreign_peaks);
      h.interaural_level = srp->get<bool>("interaural_level", h.interaural_level);
      h.onset_lookback_ms =
          srp->get_in_range<double>("onset_lookback_ms", h.onset_lookback_ms, 1.0, 1e4);
      h.onset_floor = srp->get_in_range<double>("onset_floor", h.onset_floor, 0.0, 1.0);
      h.full_band_weight =
          srp->get_in_range<double>("full_band_weight", h.full_band_weight, 0.0, 100.0);
    }
  }
  const double nyquist_hz = cfg.head.sample_rate_hz / 2.0;
  if (cfg.max_frequency_hz() > nyquist_hz) {
    throw audition.error("sample_rate_hz",
                         "the IPD, IID and GCC-PHAT bands must lie below the "
                         "Nyquist frequency " +
                             std::to_string(nyquist_hz) + " Hz");
  }
  return cfg;
}

}  // namespace sigtrack::audition

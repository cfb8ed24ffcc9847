#include "sigtrack/speaker/vad.hpp"

namespace sigtrack::speaker {

VadConfig load_vad_config(const config::Section& vad) {
  VadConfig c;
  const auto method = vad.get_choice("method", "energy", {"webrtc", "energy"});
  c.method = method == "webrtc" ? VadConfig::Method::kWebRtc : VadConfig::Method::kEnergy;
  c.min_level_dbfs = vad.get_in_range<double>("min_level_dbfs", c.min_level_dbfs, -200.0, 0.0);
  const auto likelihood =
      vad.get_choice("webrtc_likelihood", "very_low", {"very_low", "low", "moderate", "high"});
  c.webrtc_likelihood = likelihood == "very_low"   ? VadConfig::Likelihood::kVeryLow
                        : likelihood == "low"      ? VadConfig::Likelihood::kLow
                        : likelihood == "moderate" ? VadConfig::Likelihood::kModerate
                                                   : VadConfig::Likelihood::kHigh;
  c.energy_threshold_db =
      vad.get_in_range<double>("energy_threshold_db", c.energy_threshold_db, 0.0, 60.0);
  c.floor_rise_db_per_s =
      vad.get_in_range<double>("floor_rise_db_per_s", c.floor_rise_db_per_s, 0.0, 100.0);
  c.hangover_ms = vad.get_in_range<double>("hangover_ms", c.hangover_ms, 0.0, 5000.0);
  return c;
}

}  // namespace sigtrack::speaker

#include "sigtrack/speaker/mfcc.hpp"

namespace sigtrack::speaker {

MfccConfig load_mfcc_config(const config::Section& s) {
  MfccConfig c;
  c.sample_rate_hz = s.get_in_range<int>("sample_rate_hz", c.sample_rate_hz, 4000, 192000);
  c.frame_ms = s.get_in_range<double>("frame_ms", c.frame_ms, 5.0, 100.0);
  c.hop_ms = s.get_in_range<double>("hop_ms", c.hop_ms, 1.0, 100.0);
  c.preemphasis = s.get_in_range<double>("preemphasis", c.preemphasis, 0.0, 1.0);
  c.mel_filters = s.get_in_range<int>("mel_filters", c.mel_filters, 2, 128);
  c.min_hz = s.get_in_range<double>("min_hz", c.min_hz, 0.0, 96000.0);
  c.max_hz = s.get_in_range<double>("max_hz", c.max_hz, 1.0, 96000.0);
  c.cepstra = s.get_in_range<int>("cepstra", c.cepstra, 1, 127);
  c.delta_window = s.get_in_range<int>("delta_window", c.delta_window, 0, 10);
  c.log_floor = s.get_in_range<double>("log_floor", c.log_floor, 1e-30, 1.0);
  c.dynamic_range_db = s.get_in_range<double>("dynamic_range_db", c.dynamic_range_db, 0.0, 200.0);
  if (const auto n = s.optional_section("noise_subtraction")) {
    c.noise_window_ms = n->get_in_range<double>("window_ms", c.noise_window_ms, 0.0, 60'000.0);
    c.noise_smoothing = n->get_in_range<double>("smoothing", c.noise_smoothing, 0.0, 0.999);
    c.noise_bias = n->get_in_range<double>("bias", c.noise_bias, 0.0, 100.0);
    c.over_subtraction =
        n->get_in_range<double>("over_subtraction", c.over_subtraction, 0.0, 100.0);
    c.spectral_floor = n->get_in_range<double>("spectral_floor", c.spectral_floor, 0.0, 1.0);
  }
  if (c.max_hz > c.sample_rate_hz / 2.0)
    throw s.error("max_hz", "must be at most half of sample_rate_hz (" +
                                std::to_string(c.sample_rate_hz / 2) + " Hz)");
  if (c.min_hz >= c.max_hz) throw s.error("min_hz", "must be below max_hz");
  if (c.cepstra >= c.mel_filters) throw s.error("cepstra", "must be fewer than mel_filters");
  if (c.hop_ms > c.frame_ms) throw s.error("hop_ms", "must not exceed frame_ms");
  return c;
}

Normalisation load_normalisation(const config::Section& s) {
  const auto n = s.get_choice("normalisation", "mean", {"none", "mean", "mean_variance"});
  return n == "none"   ? Normalisation::kNone
         : n == "mean" ? Normalisation::kMean
                       : Normalisation::kMeanVariance;
}

}  // namespace sigtrack::speaker

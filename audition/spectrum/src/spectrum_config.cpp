#include "sigtrack/audition/spectrum_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sigtrack::audition {
namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("audition spectrum config: " + field + " " + what);
}

void check(bool ok, const std::string& field, const std::string& what) {
  if (!ok) bad(field, what);
}

}  // namespace

WindowKind window_kind_from_name(const std::string& name) {
  if (name == "hann") return WindowKind::kHann;
  if (name == "blackman") return WindowKind::kBlackman;
  throw std::invalid_argument("unknown window '" + name + "' (expected hann or blackman)");
}

const char* window_kind_name(WindowKind kind) {
  switch (kind) {
    case WindowKind::kHann:
      return "hann";
    case WindowKind::kBlackman:
      return "blackman";
  }
  return "?";
}

void validate(const StftConfig& c) {
  check(c.sample_rate_hz >= 1000 && c.sample_rate_hz <= 384000, "sample_rate_hz",
        "must be in [1000, 384000], got " + std::to_string(c.sample_rate_hz));
  check(c.channels >= 2 && c.channels <= 8, "channels",
        "must be in [2, 8] (left ear, right ear, optional inner microphones), got " +
            std::to_string(c.channels));
  check(c.frame_size >= 64 && c.frame_size <= 65536 && c.frame_size % 2 == 0, "stft.frame_size",
        "must be even and in [64, 65536], got " + std::to_string(c.frame_size));
  check(c.hop_size >= 1 && c.hop_size <= c.frame_size, "stft.hop_size",
        "must be in [1, frame_size = " + std::to_string(c.frame_size) +
            "] (a longer hop would skip samples), got " + std::to_string(c.hop_size));
}

void validate(const SpectrumConfig& c) {
  validate(c.stft);
  const double nyquist = c.stft.sample_rate_hz / 2.0;
  const PeakConfig& p = c.peaks;
  check(p.min_hz >= 0.0 && p.min_hz < p.max_hz, "peaks.min_hz",
        "must be >= 0 and below peaks.max_hz, got " + std::to_string(p.min_hz));
  check(p.max_hz < nyquist, "peaks.max_hz",
        "must be below the Nyquist frequency " + std::to_string(nyquist) + ", got " +
            std::to_string(p.max_hz));
  check(p.min_snr_db >= -20.0 && p.min_snr_db <= 100.0, "peaks.min_snr_db",
        "must be in [-20, 100]");
  check(p.neighbourhood_bins >= 1 && p.neighbourhood_bins <= 64, "peaks.neighbourhood_bins",
        "must be in [1, 64]");
  check(p.max_peaks >= 1, "peaks.max_peaks", "must be >= 1");
  check(p.onset_lookback_ms >= 0.0, "peaks.onset_lookback_ms", "must be >= 0");
  const NoiseFloorConfig& f = c.noise_floor;
  check(f.time_constant_ms > 0.0, "noise_floor.time_constant_ms", "must be > 0");
  check(f.update_below_db > 0.0, "noise_floor.update_below_db", "must be > 0");
  check(f.rise_db_per_s >= 0.0, "noise_floor.rise_db_per_s", "must be >= 0");
  check(f.min_window_ms > 0.0, "noise_floor.min_window_ms", "must be > 0");
  check(f.min_sub_windows >= 1, "noise_floor.min_sub_windows", "must be >= 1");
  check(f.min_smoothing_ms > 0.0, "noise_floor.min_smoothing_ms", "must be > 0");
  check(f.cap_above_min_db > 0.0, "noise_floor.cap_above_min_db", "must be > 0");
  check(f.min_power > 0.0, "noise_floor.min_power", "must be > 0");
}

SpectrumConfig load_spectrum_config(const config::Section& audition, double cycle_ms,
                                    int channels) {
  if (!(cycle_ms > 0.0)) {
    throw std::invalid_argument("load_spectrum_config: the event cycle must be > 0 ms");
  }
  SpectrumConfig c;
  c.stft.channels = channels;
  c.stft.sample_rate_hz =
      audition.get_in_range<int>("sample_rate_hz", c.stft.sample_rate_hz, 1000, 384000);
  // The hop is the event cycle (issue 4: "hop = the event cycle, 30-40 ms").
  c.stft.hop_size = static_cast<int>(std::lround(cycle_ms * c.stft.sample_rate_hz / 1000.0));

  if (const auto s = audition.optional_section("stft")) {
    c.stft.frame_size = s->get_in_range<int>("frame_size", c.stft.frame_size, 64, 65536);
    if (c.stft.frame_size % 2 != 0) throw s->error("frame_size", "must be even");
    c.stft.window = window_kind_from_name(s->get_choice("window", "hann", {"hann", "blackman"}));
  }
  if (c.stft.frame_size < c.stft.hop_size) {
    const std::string what = "frame_size " + std::to_string(c.stft.frame_size) +
                             " is shorter than the hop (the event cycle, " +
                             std::to_string(cycle_ms) + " ms = " + std::to_string(c.stft.hop_size) +
                             " samples): frames would skip samples";
    if (const auto s = audition.optional_section("stft")) throw s->error("frame_size", what);
    throw audition.error(what);
  }
  const double nyquist = c.stft.sample_rate_hz / 2.0;

  if (const auto s = audition.optional_section("peaks")) {
    PeakConfig& p = c.peaks;
    p.min_hz = s->get_in_range<double>("min_hz", p.min_hz, 0.0, nyquist);
    p.max_hz = s->get_in_range<double>("max_hz", p.max_hz, 0.0, nyquist * 0.999);
    if (!(p.min_hz < p.max_hz)) throw s->error("max_hz", "must be above peaks.min_hz");
    p.min_snr_db = s->get_in_range<double>("min_snr_db", p.min_snr_db, -20.0, 100.0);
    p.neighbourhood_bins = s->get_in_range<int>("neighbourhood_bins", p.neighbourhood_bins, 1, 64);
    p.max_peaks = s->get_in_range<int>("max_peaks", p.max_peaks, 1, 4096);
    p.onset_lookback_ms =
        s->get_in_range<double>("onset_lookback_ms", p.onset_lookback_ms, 0.0, 10'000.0);
  }
  if (const auto s = audition.optional_section("noise_floor")) {
    NoiseFloorConfig& f = c.noise_floor;
    f.time_constant_ms = s->get_in_range<double>("time_constant_ms", f.time_constant_ms, 1.0, 1e6);
    f.update_below_db = s->get_in_range<double>("update_below_db", f.update_below_db, 0.1, 60.0);
    f.rise_db_per_s = s->get_in_range<double>("rise_db_per_s", f.rise_db_per_s, 0.0, 1000.0);
    f.min_window_ms = s->get_in_range<double>("min_window_ms", f.min_window_ms, 1.0, 1e6);
    f.min_sub_windows = s->get_in_range<int>("min_sub_windows", f.min_sub_windows, 1, 64);
    f.min_smoothing_ms = s->get_in_range<double>("min_smoothing_ms", f.min_smoothing_ms, 1.0, 1e5);
    f.cap_above_min_db =
        s->get_in_range<double>("cap_above_min_db", f.cap_above_min_db, 0.1, 200.0);
    f.min_power = s->get_in_range<double>("min_power", f.min_power, 1e-30, 1.0);
  }
  validate(c);
  return c;
}

}  // namespace sigtrack::audition

// The spectrum part's configuration: the keys of config/sound.yaml, the block proposed for it,
// and errors placed at the offending key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sigtrack/audition/spectrum_config.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {
namespace {

using config::ConfigDocument;
using config::ConfigError;

// The block of audition keys this part reads (kept in step with the report to the lead, who
// adds it to config/sound.yaml): every value is the struct's default.
constexpr const char* kProposedBlock = R"(
audition:
  sample_rate_hz: 48000
  stft:
    frame_size: 4096
    window: hann
  peaks:
    min_hz: 90
    max_hz: 3000
    min_snr_db: 8
    neighbourhood_bins: 1
    max_peaks: 80
    onset_lookback_ms: 90
  noise_floor:
    time_constant_ms: 300
    update_below_db: 7
    rise_db_per_s: 5
    min_window_ms: 1500
    min_sub_windows: 5
    min_smoothing_ms: 75
    cap_above_min_db: 6
    min_power: 1.0e-14
)";

TEST(SpectrumConfig, TheProposedBlockHoldsTheDefaultsAndEveryKeyIsRead) {
  auto doc = ConfigDocument::from_string(kProposedBlock, "proposed.yaml");
  const SpectrumConfig c = load_spectrum_config(doc.root().section("audition"), 30.0);
  EXPECT_NO_THROW(doc.check_all_keys_used());
  const SpectrumConfig d;
  EXPECT_EQ(c.stft.sample_rate_hz, d.stft.sample_rate_hz);
  EXPECT_EQ(c.stft.frame_size, d.stft.frame_size);
  EXPECT_EQ(c.stft.hop_size, 1440);  // 30 ms at 48 kHz
  EXPECT_EQ(c.stft.window, d.stft.window);
  EXPECT_EQ(c.peaks.min_hz, d.peaks.min_hz);
  EXPECT_EQ(c.peaks.max_hz, d.peaks.max_hz);
  EXPECT_EQ(c.peaks.min_snr_db, d.peaks.min_snr_db);
  EXPECT_EQ(c.peaks.neighbourhood_bins, d.peaks.neighbourhood_bins);
  EXPECT_EQ(c.peaks.max_peaks, d.peaks.max_peaks);
  EXPECT_EQ(c.peaks.onset_lookback_ms, d.peaks.onset_lookback_ms);
  EXPECT_EQ(c.noise_floor.time_constant_ms, d.noise_floor.time_constant_ms);
  EXPECT_EQ(c.noise_floor.update_below_db, d.noise_floor.update_below_db);
  EXPECT_EQ(c.noise_floor.rise_db_per_s, d.noise_floor.rise_db_per_s);
  EXPECT_EQ(c.noise_floor.min_window_ms, d.noise_floor.min_window_ms);
  EXPECT_EQ(c.noise_floor.min_sub_windows, d.noise_floor.min_sub_windows);
  EXPECT_EQ(c.noise_floor.min_smoothing_ms, d.noise_floor.min_smoothing_ms);
  EXPECT_EQ(c.noise_floor.cap_above_min_db, d.noise_floor.cap_above_min_db);
  EXPECT_EQ(c.noise_floor.min_power, d.noise_floor.min_power);
}

TEST(SpectrumConfig, ReadsTheProjectsSoundYaml) {
  const char* source = std::getenv("SIGTRACK_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "SIGTRACK_SOURCE_DIR is not set (ctest sets it)";
  const auto path = std::filesystem::path(source) / "config" / "sound.yaml";
  auto doc = config::load_config_file(path);
  const auto root = doc.root();
  const double cycle_ms = root.section("node").required<int>("cycle_ms");
  const SpectrumConfig c = load_spectrum_config(root.section("audition"), cycle_ms);
  // The papers' numbers as config/sound.yaml writes them.
  EXPECT_EQ(c.stft.sample_rate_hz, 48000);
  EXPECT_EQ(c.peaks.min_hz, 90.0);
  EXPECT_EQ(c.peaks.max_hz, 3000.0);
  EXPECT_EQ(c.stft.hop_size, static_cast<int>(cycle_ms * 48));
}

TEST(SpectrumConfig, TheHopIsTheEventCycle) {
  auto doc = ConfigDocument::from_string("audition: {}\n");
  EXPECT_EQ(load_spectrum_config(doc.root().section("audition"), 40.0).stft.hop_size, 1920);
  EXPECT_THROW(load_spectrum_config(doc.root().section("audition"), 0.0), std::invalid_argument);
}

// The ConfigError of loading `yaml`, or a failure.
ConfigError error_of(const std::string& yaml, double cycle_ms = 30.0) {
  auto doc = ConfigDocument::from_string(yaml, "bad.yaml");
  try {
    load_spectrum_config(doc.root().section("audition"), cycle_ms);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ConfigError("", 0, 0, "", "");
}

TEST(SpectrumConfig, BadValuesAreErrorsAtTheirKey) {
  EXPECT_EQ(error_of("audition:\n  stft:\n    frame_size: 4095\n").key(),
            "audition.stft.frame_size");
  EXPECT_EQ(error_of("audition:\n  stft:\n    frame_size: 1024\n", 40.0).key(),
            "audition.stft.frame_size");  // shorter than the 1920-sample hop
  EXPECT_EQ(error_of("audition:\n  stft:\n    window: kaiser\n").key(), "audition.stft.window");
  EXPECT_EQ(error_of("audition:\n  peaks:\n    max_hz: 30000\n").key(), "audition.peaks.max_hz");
  EXPECT_EQ(error_of("audition:\n  peaks:\n    min_hz: 500\n    max_hz: 400\n").key(),
            "audition.peaks.max_hz");
  EXPECT_EQ(error_of("audition:\n  noise_floor:\n    time_constant_ms: 0\n").key(),
            "audition.noise_floor.time_constant_ms");
  const ConfigError e = error_of("audition:\n  peaks:\n    min_snr_db: fast\n");
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_EQ(e.line(), 3);
}

TEST(SpectrumConfig, AnUnknownKeyIsReportedByTheDocument) {
  auto doc = ConfigDocument::from_string("audition:\n  stft:\n    frame_sise: 2048\n", "typo.yaml");
  load_spectrum_config(doc.root().section("audition"), 30.0);
  EXPECT_THROW(doc.check_all_keys_used(), ConfigError);
}

}  // namespace
}  // namespace sigtrack::audition

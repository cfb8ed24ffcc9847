#pragma once
// Interaural tables from measurements: a SOFA file of head-related impulse responses (libmysofa),
// and the calibration file a calibration tool writes from recordings of a source at known
// directions (how HARK users calibrate their robots). These are the localizer's only file I/O.
//
// Calibration file (YAML, read through sigtrack::config so errors carry file:line:key):
//
//   interaural_calibration:
//     format_version: 1
//     description: "KEMAR, MIT normal pinna, elevation 0"   # free text
//     frequency_step_hz: 11.71875      # column k is k * frequency_step_hz, from 0 Hz
//     frequency_count: 257
//     directions:                      # uniform azimuth steps, increasing (degrees, + = left)
//       - azimuth_deg: -90
//         ipd_rad: [0, ...]            # frequency_count values, unwrapped along frequency,
//         iid_db: [0, ...]             #   IPD = arg(X_L conj(X_R)), IID = 10 log10(P_L / P_R)
//       - azimuth_deg: -85
//         ...

#include <filesystem>

#include "sigtrack/audition/interaural_model.hpp"

namespace sigtrack::audition {

// IPD and IID of the measured HRIR pairs at `elevation_deg` on the azimuth grid, from their
// FFTs (fft_size points at sample_rate_hz, libmysofa resampling the file to that rate), up to
// max_frequency_hz. Throws std::runtime_error naming the path if the file cannot be read.
InterauralTable tabulate_sofa(const std::filesystem::path& path, const AzimuthGridConfig& azimuth,
                              double elevation_deg, int sample_rate_hz, int fft_size,
                              double max_frequency_hz);

// Throws config::ConfigError (file:line:key) for a malformed file.
InterauralTable read_calibration_file(const std::filesystem::path& path);
// Throws std::runtime_error naming the path if it cannot be written.
void write_calibration_file(const std::filesystem::path& path, const InterauralTable& table);

}  // namespace sigtrack::audition

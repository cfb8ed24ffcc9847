#pragma once
// Where a recording sits on the time base (DESIGN.md, "Time").
//
// Offline, the time base starts at 0 at a recording's first sample, so outputs line up with a
// scene's truth file. A sidecar file beside the recording can say otherwise:
//
//   <recording>.time.yaml      e.g. talk.wav.time.yaml, walk.avi.time.yaml, frames.time.yaml
//                              (for an image folder "frames/"; beside the folder, not inside)
//
//   start_time_ns: 1700000000000000000   # optional: capture time of the first sample/frame
//   frame_times_ns: [0, 33366666, ...]   # optional, video and image folders only: one per frame,
//                                        # relative to start_time_ns; overrides index / fps
//
// Both keys are optional; any other key is an error (a misspelt key must not silently shift
// every timestamp). frame_times_ns must not decrease.

#include <filesystem>
#include <optional>
#include <vector>

#include "sigtrack/clock/clock.hpp"

namespace sigtrack::sources {

struct RecordingTimes {
  clock::Nanos start_time_ns = 0;
  // Empty when the sidecar gives none: times then follow from index / rate.
  std::vector<clock::Nanos> frame_times_ns;
};

// "<recording>.time.yaml", made absolute and normalised ("frames/" → ".../frames.time.yaml").
std::filesystem::path sidecar_path(const std::filesystem::path& recording);

// The sidecar's contents, or std::nullopt when there is none. A sidecar that exists but does not
// parse, has an unknown key or a decreasing frame_times_ns throws SourceError naming the file.
std::optional<RecordingTimes> read_sidecar(const std::filesystem::path& recording);

// What a backend uses: the sidecar's times, with start_time_ns replaced by `start_override_ns`
// when given (AudioSourceOptions/VideoSourceOptions::start_time_ns); zero start otherwise.
RecordingTimes recording_times(const std::filesystem::path& recording,
                               std::optional<clock::Nanos> start_override_ns);

}  // namespace sigtrack::sources

#pragma once
// The `source.capture` section every audio node reads (sig-sound, sig-speaker): how to open a
// live ALSA device. Recordings and the simulator ignore it.
//
//   source:
//     capture:
//       sample_bits: 16          # 16 or 32
//       channel_map: [0, 1]      # device channels -> left ear, right ear[, inner left, inner right]
//       device_channels: 0       # 0 = highest channel_map entry + 1
//       period_frames: 480
//       buffer_frames: 9600
//       read_timeout_ms: 1000
//       xrun_log_interval_ms: 1000

#include "sigtrack/config/config.hpp"
#include "sigtrack/sources/audio_source.hpp"

namespace sigtrack::sources {

// Absent keys keep CaptureOptions' defaults; `sample_rate_hz` is the node's audio rate.
// Throws config::ConfigError (file, line, key) for a value out of range.
CaptureOptions load_capture_options(const config::Section& capture, int sample_rate_hz);

}  // namespace sigtrack::sources

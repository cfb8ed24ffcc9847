#pragma once
// The scene simulator as a live input of the sensor nodes: `--input sim:SCENE.yaml` opens an audio
// source (sig-sound, sig-speaker; this header, sigtrack::sim_live), a camera (sig-face) or a stereo
// pair (sig-stereo; live_sources.hpp, sigtrack::sim_live_video, with OpenCV) that renders
// the scene as it goes, with the body yaw from the node's BodyYawFeed (motor state events), so the
// system runs closed loop: when the motor turns the body, what the ears hear and the cameras see
// turns with it.
//
// Scene clock: scene time = clock.now_ns() - start, with start = the options' start_time_ns when
// given (every node given the same start and a clock in the master time base renders the same
// moment) or the clock's reading at the first read. Capture times are start + scene time.
//   Pace::kRealtime: a read blocks until the end of the block (audio) or the frame's time (video)
//     has been reached on the clock, then renders it with the body yaw of that moment. A source
//     whose first read comes after the start joins the running scene at the present moment.
//   Pace::kFast: from the scene's start, as fast as the CPU renders, without waiting.
// The stream ends at the scene's end. Before the feed has any motor state, the body follows the
// scene's own body-yaw key-frames (open loop).
//
// A node's main: auto feed = std::make_shared<sim::BodyYawFeed>();
//                sim::register_live_audio_source(feed);   // or register_live_sources(feed)
//                ... on each MotorState event: sim::update_from_motor_state(*feed, state);

#include <memory>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sim {

struct LiveAudioOptions {
  // The scene's four microphones (ears, inner body mics) unless the node asks for 2 channels
  // (AudioSourceOptions::expect_channels).
  int default_channels = 4;
  // 48 kHz (issue 3) unless the node asks for another rate (expect_sample_rate_hz): the
  // simulator renders at any rate, nothing is resampled after rendering.
  int default_sample_rate_hz = 48000;
};

// The audio source for a `sim:` URI. `feed` may be null (open loop: the scene's key-frames).
// A scene that cannot be loaded (missing file, bad key), a missing head model or voice is a
// SourceError naming the file; a channel count other than 2 or 4 too.
std::unique_ptr<sources::AudioSource> open_live_audio_source(
    const sources::InputUri& uri, const sources::AudioSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveAudioOptions& live = {});

// Registers it for InputUri::Scheme::kSim (sources::open_audio_source then opens `sim:` inputs),
// following `feed`. Replaces whatever audio backend was registered for sim:.
void register_live_audio_source(std::shared_ptr<const BodyYawFeed> feed,
                                LiveAudioOptions live = {});
// Removes it again (sim: audio is then "not built in this build").
void unregister_live_audio_source();

}  // namespace sigtrack::sim

#pragma once
// The scene simulator as a live input of the sensor nodes: `--input sim:SCENE.yaml` opens an audio
// source (sig-sound, sig-speaker), a camera (sig-face) or a stereo pair (sig-stereo) that renders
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
//                sim::register_live_sources(feed);
//                ... on each MotorState event: sim::update_from_motor_state(*feed, state);

#include <memory>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sim/video.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/sources/video_source.hpp"

namespace sigtrack::sim {

struct LiveSourceOptions {
  VideoOptions video;  // camera and stereo rendering: lighting, sensor noise, face changes
  // The scene's four microphones (ears, inner body mics) unless the node asks for 2 channels
  // (AudioSourceOptions::expect_channels).
  int default_channels = 4;
  // 48 kHz (issue 3) unless the node asks for another rate (expect_sample_rate_hz): the
  // simulator renders at any rate, nothing is resampled after rendering.
  int default_sample_rate_hz = 48000;
};

// The three sources for a `sim:` URI. `feed` may be null (open loop: the scene's key-frames).
// A scene that cannot be loaded (missing file, bad key), a missing head model, face image or voice
// is a SourceError naming the file; a channel count other than 2 or 4 too.
std::unique_ptr<sources::AudioSource> open_live_audio_source(
    const sources::InputUri& uri, const sources::AudioSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live = {});
std::unique_ptr<sources::VideoSource> open_live_video_source(
    const sources::InputUri& uri, const sources::VideoSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live = {});
std::unique_ptr<sources::StereoSource> open_live_stereo_source(
    const sources::InputUri& uri, const sources::StereoSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live = {});

// Registers the three for InputUri::Scheme::kSim (sources::open_audio_source and its siblings
// then open `sim:` inputs), all following `feed`. Replaces whatever was registered for sim:.
void register_live_sources(std::shared_ptr<const BodyYawFeed> feed, LiveSourceOptions live = {});
// Removes them again (sim: inputs are then "not built in this build").
void unregister_live_sources();

}  // namespace sigtrack::sim

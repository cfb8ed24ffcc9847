#pragma once
// The scene simulator's live cameras and stereo pair (sig-face, sig-stereo), beside its live audio
// source (live_audio_source.hpp, where the scene clock and the closed loop are described).

#include <memory>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sim/body_yaw_feed.hpp"
#include "sigtrack/sim/live_audio_source.hpp"
#include "sigtrack/sim/video.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/sources/video_source.hpp"

namespace sigtrack::sim {

struct LiveSourceOptions : LiveAudioOptions {
  VideoOptions video;  // camera and stereo rendering: lighting, sensor noise, face changes
};

// The camera and the stereo pair for a `sim:` URI. `feed` may be null (open loop: the scene's
// key-frames). A scene that cannot be loaded, a missing face image is a SourceError naming the
// file.
std::unique_ptr<sources::VideoSource> open_live_video_source(
    const sources::InputUri& uri, const sources::VideoSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live = {});
std::unique_ptr<sources::StereoSource> open_live_stereo_source(
    const sources::InputUri& uri, const sources::StereoSourceOptions& options, clock::Clock& clock,
    std::shared_ptr<const BodyYawFeed> feed, const LiveSourceOptions& live = {});

// Registers all three (audio, camera, stereo) for InputUri::Scheme::kSim, all following `feed`.
// Replaces whatever was registered for sim:.
void register_live_sources(std::shared_ptr<const BodyYawFeed> feed, LiveSourceOptions live = {});
// Removes them again (sim: inputs are then "not built in this build").
void unregister_live_sources();

}  // namespace sigtrack::sim

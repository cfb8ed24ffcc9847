#pragma once
// The video and stereo recorders and start holds of recorder.hpp (see there for the files they
// write), in sigtrack::video_sources: the audio nodes link neither these nor OpenCV.

#include <filesystem>
#include <memory>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/sources/recorder.hpp"
#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/sources/video_source.hpp"

namespace sigtrack::sources {

// The decorators: read() passes the inner source's frames on unchanged and writes them. Throws
// SourceError when a file cannot be created or written.
std::unique_ptr<VideoSource> record_video_source(std::unique_ptr<VideoSource> inner,
                                                 const RecorderOptions& options,
                                                 RecorderFiles* files = nullptr);
std::unique_ptr<StereoSource> record_stereo_source(std::unique_ptr<StereoSource> inner,
                                                   const RecorderOptions& options,
                                                   RecorderFiles* files = nullptr);

// What a node main calls on the source it opened (the video twins of recorder.hpp's).
std::unique_ptr<VideoSource> wrap_node_source(
    std::unique_ptr<VideoSource> source, const InputUri& uri, const VideoSourceOptions& options,
    clock::Clock& clock, const std::filesystem::path& record_dir, const std::string& name);
std::unique_ptr<StereoSource> wrap_node_source(
    std::unique_ptr<StereoSource> source, const InputUri& uri, const StereoSourceOptions& options,
    clock::Clock& clock, const std::filesystem::path& record_dir, const std::string& name);

}  // namespace sigtrack::sources

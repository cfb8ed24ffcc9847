#pragma once
// The built-in video and stereo backends, one source file each; the factories install them in
// their registries (the audio ones: audio_backends.hpp).

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "sigtrack/sources/stereo_source.hpp"
#include "sigtrack/sources/video_source.hpp"

namespace sigtrack::sources::details {

// Frame `index` of a constant-rate stream, relative to its start; rounded to the nanosecond.
inline clock::Nanos frame_offset_from_fps_ns(std::uint64_t index, double fps) {
  return std::llround(static_cast<double>(index) * static_cast<double>(clock::kNanosPerSecond) /
                      fps);
}

inline bool valid_fps(double fps) { return std::isfinite(fps) && fps > 0.0; }

inline std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// opencv_video_file_source.cpp: file:
std::unique_ptr<VideoSource> open_opencv_video_file_source(const InputUri& uri,
                                                           const VideoSourceOptions& options,
                                                           clock::Clock& clock);
// image_folder_source.cpp: images:
std::unique_ptr<VideoSource> open_image_folder_source(const InputUri& uri,
                                                      const VideoSourceOptions& options,
                                                      clock::Clock& clock);
// pair_source.cpp: pair:
std::unique_ptr<StereoSource> open_pair_source(const InputUri& uri,
                                               const StereoSourceOptions& options,
                                               clock::Clock& clock);

// side_by_side_source.cpp: sbs:
std::unique_ptr<StereoSource> open_side_by_side_source(const InputUri& uri,
                                                       const StereoSourceOptions& options,
                                                       clock::Clock& clock);

}  // namespace sigtrack::sources::details

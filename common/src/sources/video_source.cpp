#include "sigtrack/sources/video_source.hpp"

#include "details/video_backends.hpp"
#include "details/registry.hpp"

namespace sigtrack::sources {
namespace details {
// opencv_camera_source.cpp (sig-face, issue 5): camera: and v4l2:
std::unique_ptr<VideoSource> open_opencv_camera_source(const InputUri& uri,
                                                       const VideoSourceOptions& options,
                                                       clock::Clock& clock);
}  // namespace details
namespace {

details::BackendRegistry<VideoBackendFactory>& registry() {
  static details::BackendRegistry<VideoBackendFactory> instance{
      {InputUri::Scheme::kFile, &details::open_opencv_video_file_source},
      {InputUri::Scheme::kImages, &details::open_image_folder_source},
      {InputUri::Scheme::kCamera, &details::open_opencv_camera_source},
      {InputUri::Scheme::kV4l2, &details::open_opencv_camera_source},
  };
  return instance;
}

}  // namespace

VideoSource::~VideoSource() = default;

std::unique_ptr<VideoSource> open_video_source(const InputUri& uri,
                                               const VideoSourceOptions& options,
                                               clock::Clock& clock) {
  const auto factory = registry().get(uri.scheme);
  if (!factory) details::throw_no_backend("video", uri);
  return factory(uri, options, clock);
}

VideoBackendFactory register_video_backend(InputUri::Scheme scheme, VideoBackendFactory factory) {
  return registry().set(scheme, std::move(factory));
}

bool has_video_backend(InputUri::Scheme scheme) {
  return static_cast<bool>(registry().get(scheme));
}

}  // namespace sigtrack::sources

#include "sigtrack/sources/stereo_source.hpp"

#include "details/video_backends.hpp"
#include "details/registry.hpp"

namespace sigtrack::sources {
namespace {

details::BackendRegistry<StereoBackendFactory>& registry() {
  static details::BackendRegistry<StereoBackendFactory> instance{
      {InputUri::Scheme::kPair, &details::open_pair_source},
      {InputUri::Scheme::kSideBySide, &details::open_side_by_side_source},
  };
  return instance;
}

}  // namespace

StereoSource::~StereoSource() = default;

std::unique_ptr<StereoSource> open_stereo_source(const InputUri& uri,
                                                 const StereoSourceOptions& options,
                                                 clock::Clock& clock) {
  const auto factory = registry().get(uri.scheme);
  if (!factory) details::throw_no_backend("stereo", uri);
  return factory(uri, options, clock);
}

StereoBackendFactory register_stereo_backend(InputUri::Scheme scheme,
                                             StereoBackendFactory factory) {
  return registry().set(scheme, std::move(factory));
}

bool has_stereo_backend(InputUri::Scheme scheme) {
  return static_cast<bool>(registry().get(scheme));
}

}  // namespace sigtrack::sources

#include "sigtrack/sources/audio_source.hpp"

#include <stdexcept>

#include "details/alsa_capture.hpp"
#include "details/audio_backends.hpp"
#include "details/registry.hpp"

namespace sigtrack::sources {
namespace {

details::BackendRegistry<AudioBackendFactory>& registry() {
  static details::BackendRegistry<AudioBackendFactory> instance{
      {InputUri::Scheme::kFile, &details::open_sndfile_audio_source},
      {InputUri::Scheme::kAlsa, &details::open_alsa_audio_source},
  };
  return instance;
}

}  // namespace

AudioSource::~AudioSource() = default;

clock::Nanos frame_offset_ns(std::uint64_t frame_index, int sample_rate_hz) {
  if (sample_rate_hz <= 0) throw std::invalid_argument("frame_offset_ns: sample rate must be > 0");
  const auto rate = static_cast<std::uint64_t>(sample_rate_hz);
  const auto ns = static_cast<std::uint64_t>(clock::kNanosPerSecond);
  // Whole seconds and the remainder apart: exact, and no overflow of frame_index * 1e9.
  return static_cast<clock::Nanos>((frame_index / rate) * ns + (frame_index % rate) * ns / rate);
}

std::unique_ptr<AudioSource> open_audio_source(const InputUri& uri,
                                               const AudioSourceOptions& options,
                                               clock::Clock& clock) {
  const auto factory = registry().get(uri.scheme);
  if (!factory) details::throw_no_backend("audio", uri);
  return factory(uri, options, clock);
}

AudioBackendFactory register_audio_backend(InputUri::Scheme scheme, AudioBackendFactory factory) {
  return registry().set(scheme, std::move(factory));
}

bool has_audio_backend(InputUri::Scheme scheme) {
  return static_cast<bool>(registry().get(scheme));
}

}  // namespace sigtrack::sources

#pragma once
// The built-in audio backends, one source file each; the factory installs them in its registry.

#include <memory>

#include "sigtrack/sources/audio_source.hpp"

namespace sigtrack::sources::details {

// sndfile_audio_source.cpp: file:
std::unique_ptr<AudioSource> open_sndfile_audio_source(const InputUri& uri,
                                                       const AudioSourceOptions& options,
                                                       clock::Clock& clock);

}  // namespace sigtrack::sources::details

#pragma once
// The scheme → backend table behind open_audio_source/open_video_source/open_stereo_source.
// Built-in backends are installed when the table is first used (not by static initialisers in
// object files, which a static library's link would drop); later backends call register_*().

#include <initializer_list>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sources::details {

template <typename Factory>
class BackendRegistry {
 public:
  // The built-in backends.
  BackendRegistry(std::initializer_list<std::pair<const InputUri::Scheme, Factory>> builtins)
      : factories_(builtins) {}

  Factory set(InputUri::Scheme scheme, Factory factory) {
    std::lock_guard lock(mutex_);
    Factory previous;
    if (auto it = factories_.find(scheme); it != factories_.end()) {
      previous = std::move(it->second);
      factories_.erase(it);
    }
    if (factory) factories_.emplace(scheme, std::move(factory));
    return previous;
  }

  // A copy, so the factory runs without the lock held (it may open files, block, register).
  Factory get(InputUri::Scheme scheme) const {
    std::lock_guard lock(mutex_);
    auto it = factories_.find(scheme);
    return it == factories_.end() ? Factory{} : it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<InputUri::Scheme, Factory> factories_;
};

// kind: "audio", "video" or "stereo". Says who provides the scheme when it is one that kind of
// input will have, or which schemes that kind takes when it is not.
[[noreturn]] void throw_no_backend(std::string_view kind, const InputUri& uri);

}  // namespace sigtrack::sources::details

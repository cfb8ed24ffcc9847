#include <string>

#include "details/registry.hpp"

namespace sigtrack::sources::details {
namespace {

using Scheme = InputUri::Scheme;

// Who will provide a scheme this kind of input takes but the foundation does not build.
const char* provider(std::string_view kind, Scheme scheme) {
  if (scheme == Scheme::kSim) return "the scene simulator (sim/)";
  if (kind == "audio" && scheme == Scheme::kAlsa) return "the ALSA backend of sig-sound";
  if (kind == "video" && (scheme == Scheme::kCamera || scheme == Scheme::kV4l2)) {
    return "the live-camera backend of sig-face";
  }
  return nullptr;
}

const char* accepted(std::string_view kind) {
  if (kind == "audio") return "alsa:, file:, sim:";
  if (kind == "video") return "file:, images:, camera:, v4l2:, sim:";
  return "pair:LEFT,RIGHT, sbs:INPUT, sim:";
}

}  // namespace

void throw_no_backend(std::string_view kind, const InputUri& uri) {
  const std::string name(scheme_name(uri.scheme));
  if (const char* who = provider(kind, uri.scheme)) {
    throw SourceError(name + ": input is provided by " + who + " (not built in this build); " +
                      "cannot open " + uri.text);
  }
  if (uri.scheme == Scheme::kLog) {
    throw SourceError(uri.text + " is a recorded event log, not " + std::string(kind) + " input; " +
                      std::string(kind) + " inputs are " + accepted(kind));
  }
  throw SourceError(uri.text + " is not " + std::string(kind) + " input; " + std::string(kind) +
                    " inputs are " + accepted(kind));
}

}  // namespace sigtrack::sources::details

#include "sigtrack/sources/input_uri.hpp"

#include <array>
#include <cctype>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

namespace sigtrack::sources {
namespace {

using Scheme = InputUri::Scheme;

constexpr std::array<std::pair<std::string_view, Scheme>, 9> kSchemes{{
    {"alsa", Scheme::kAlsa},
    {"file", Scheme::kFile},
    {"v4l2", Scheme::kV4l2},
    {"camera", Scheme::kCamera},
    {"images", Scheme::kImages},
    {"pair", Scheme::kPair},
    {"sim", Scheme::kSim},
    {"log", Scheme::kLog},
    {"sbs", Scheme::kSideBySide},
}};

constexpr std::string_view kExpected =
    "alsa:DEVICE, file:PATH, v4l2:/dev/videoN, camera:N, images:DIR, pair:LEFT,RIGHT, "
    "sbs:INPUT, sim:SCENE.yaml, log:RUN.siglog|.jsonl, or an existing file or folder";

std::optional<Scheme> lookup_scheme(std::string_view name) {
  for (const auto& [n, s] : kSchemes) {
    if (n == name) return s;
  }
  return std::nullopt;
}

// RFC 3986 scheme syntax: a letter, then letters, digits, '+', '-', '.'.
bool looks_like_scheme(std::string_view s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s.front()))) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (!std::isalnum(u) && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

bool is_log_path(std::string_view path) {
  const auto ext = std::filesystem::path(path).extension();
  return ext == ".siglog" || ext == ".jsonl";
}

InputUri make(Scheme scheme, std::string target) {
  InputUri uri;
  uri.scheme = scheme;
  uri.text = std::string(scheme_name(scheme)) + ":" + target;
  uri.target = std::move(target);
  return uri;
}

[[noreturn]] void fail(std::string message) { throw std::invalid_argument(std::move(message)); }

// file:///abs and file://localhost/abs → /abs; file:rel stays rel.
std::string strip_authority(std::string_view scheme, std::string_view rest) {
  if (!rest.starts_with("//")) return std::string(rest);
  rest.remove_prefix(2);
  const auto slash = rest.find('/');
  const auto host = rest.substr(0, slash);
  if (slash == std::string_view::npos || (!host.empty() && host != "localhost")) {
    fail(std::string(scheme) + "://" + std::string(rest) + ": only local paths are supported (" +
         std::string(scheme) + ":///absolute/path or " + std::string(scheme) + ":relative/path)");
  }
  return std::string(rest.substr(slash));
}

InputUri parse_bare(std::string_view text) {
  const std::filesystem::path path(text);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    fail("input '" + std::string(text) + "' does not exist; a bare --input path must be an " +
         "existing file or folder, otherwise give a scheme (" + std::string(kExpected) + ")");
  }
  if (std::filesystem::is_directory(status)) return make(Scheme::kImages, std::string(text));
  if (is_log_path(text)) return make(Scheme::kLog, std::string(text));
  return make(Scheme::kFile, std::string(text));
}

bool is_camera_input(Scheme scheme) {
  return scheme == Scheme::kFile || scheme == Scheme::kImages || scheme == Scheme::kCamera ||
         scheme == Scheme::kV4l2;
}

// sbs:INPUT: one camera input whose frames hold both images side by side.
InputUri parse_side_by_side(std::string_view rest) {
  if (rest.empty()) fail("sbs: needs a camera input, e.g. sbs:camera:0 or sbs:rig.avi");
  InputUri inner;
  try {
    inner = parse_input_uri(rest);
  } catch (const std::invalid_argument& e) {
    fail(std::string("sbs: ") + e.what());
  }
  if (!is_camera_input(inner.scheme)) {
    fail("sbs: '" + inner.text + "' is not a camera input; expected sbs:file:, sbs:images:, " +
         "sbs:camera: or sbs:v4l2:");
  }
  InputUri uri;
  uri.scheme = Scheme::kSideBySide;
  uri.parts.push_back(inner.text);
  uri.target = inner.text;
  uri.text = "sbs:" + uri.target;
  return uri;
}

InputUri parse_pair(std::string_view rest) {
  const auto comma = rest.find(',');
  if (comma == std::string_view::npos || rest.find(',', comma + 1) != std::string_view::npos) {
    fail(
        "pair: expects two inputs separated by one comma, e.g. pair:left.avi,right.avi; got "
        "'pair:" +
        std::string(rest) + "'");
  }
  InputUri uri;
  uri.scheme = Scheme::kPair;
  const std::array<std::string_view, 2> sides{rest.substr(0, comma), rest.substr(comma + 1)};
  const std::array<std::string_view, 2> names{"left", "right"};
  for (std::size_t i = 0; i < sides.size(); ++i) {
    if (sides[i].empty()) {
      fail("pair: " + std::string(names[i]) + " side is empty; expected pair:LEFT,RIGHT");
    }
    InputUri side;
    try {
      side = parse_input_uri(sides[i]);
    } catch (const std::invalid_argument& e) {
      fail("pair: " + std::string(names[i]) + " side: " + e.what());
    }
    if (!is_camera_input(side.scheme)) {
      fail("pair: " + std::string(names[i]) + " side '" + side.text +
           "' is not a camera input; each side is file:, images:, camera: or v4l2:");
    }
    uri.parts.push_back(side.text);
  }
  uri.target = uri.parts[0] + "," + uri.parts[1];
  uri.text = "pair:" + uri.target;
  return uri;
}

InputUri parse_with_scheme(Scheme scheme, std::string_view rest) {
  const auto name = std::string(scheme_name(scheme));
  switch (scheme) {
    case Scheme::kPair:
      return parse_pair(rest);
    case Scheme::kSideBySide:
      return parse_side_by_side(rest);
    case Scheme::kAlsa:
      if (rest.empty()) fail("alsa: needs a device name, e.g. alsa:default or alsa:hw:1,0");
      return make(scheme, std::string(rest));
    case Scheme::kV4l2:
      if (rest.empty()) fail("v4l2: needs a device path, e.g. v4l2:/dev/video0");
      return make(scheme, std::string(rest));
    case Scheme::kCamera:
      if (rest.empty() || rest.size() > 4 ||
          rest.find_first_not_of("0123456789") != std::string_view::npos) {
        fail("camera: expects a camera index, e.g. camera:0; got 'camera:" + std::string(rest) +
             "'");
      }
      return make(scheme, std::string(rest));
    case Scheme::kFile:
    case Scheme::kImages:
    case Scheme::kSim:
    case Scheme::kLog: {
      std::string path = strip_authority(name, rest);
      if (path.empty()) {
        const char* example = scheme == Scheme::kFile     ? "file:x.wav"
                              : scheme == Scheme::kImages ? "images:frames/"
                              : scheme == Scheme::kSim    ? "sim:scene.yaml"
                                                          : "log:run.siglog";
        fail(name + ": needs a path, e.g. " + example);
      }
      if (scheme == Scheme::kLog && !is_log_path(path)) {
        fail("log: expects a .siglog or .jsonl file (the format follows the extension); got '" +
             path + "'");
      }
      return make(scheme, std::move(path));
    }
  }
  fail("unhandled input scheme");  // unreachable: the switch covers every Scheme
}

}  // namespace

InputUri parse_input_uri(std::string_view text) {
  if (text.empty()) fail("empty --input; expected " + std::string(kExpected));
  const auto colon = text.find(':');
  if (colon != std::string_view::npos && colon > 0) {
    const auto prefix = text.substr(0, colon);
    if (const auto scheme = lookup_scheme(prefix)) {
      return parse_with_scheme(*scheme, text.substr(colon + 1));
    }
    std::error_code ec;
    if (looks_like_scheme(prefix) && !std::filesystem::exists(std::filesystem::path(text), ec)) {
      fail("unknown input scheme '" + std::string(prefix) + ":' in '" + std::string(text) +
           "'; expected " + std::string(kExpected));
    }
  }
  return parse_bare(text);
}

std::string_view scheme_name(InputUri::Scheme scheme) {
  for (const auto& [n, s] : kSchemes) {
    if (s == scheme) return n;
  }
  return "?";
}

Pace parse_pace(std::string_view text) {
  if (text == "realtime") return Pace::kRealtime;
  if (text == "fast") return Pace::kFast;
  throw std::invalid_argument("--pace expects 'realtime' or 'fast'; got '" + std::string(text) +
                              "'");
}

std::string_view pace_name(Pace pace) { return pace == Pace::kRealtime ? "realtime" : "fast"; }

}  // namespace sigtrack::sources

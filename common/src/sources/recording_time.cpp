#include "sigtrack/sources/recording_time.hpp"

#include <yaml-cpp/yaml.h>

#include <string>
#include <system_error>

#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sources {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw SourceError("sidecar " + file.string() + ": " + what);
}

std::string where(const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}

clock::Nanos as_nanos(const std::filesystem::path& file, const YAML::Node& node,
                      const std::string& key) {
  try {
    return node.as<clock::Nanos>();
  } catch (const YAML::Exception&) {
    fail(file, key + " must be an integer number of nanoseconds" + where(node));
  }
}

}  // namespace

std::filesystem::path sidecar_path(const std::filesystem::path& recording) {
  // Normalised first, so "frames/" and "frames/." give "frames.time.yaml" beside the folder.
  std::error_code ec;
  auto p = std::filesystem::absolute(recording, ec).lexically_normal();
  if (ec) p = recording.lexically_normal();
  while (p.has_relative_path() && !p.has_filename()) p = p.parent_path();
  p += ".time.yaml";
  return p;
}

std::optional<RecordingTimes> read_sidecar(const std::filesystem::path& recording) {
  const auto file = sidecar_path(recording);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;

  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    fail(file, e.what());
  }
  RecordingTimes times;
  if (root.IsNull()) return times;  // an empty sidecar changes nothing
  if (!root.IsMap()) fail(file, "expected a map with start_time_ns and/or frame_times_ns");

  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    const auto& value = entry.second;
    if (key == "start_time_ns") {
      times.start_time_ns = as_nanos(file, value, key);
    } else if (key == "frame_times_ns") {
      if (!value.IsSequence()) fail(file, "frame_times_ns must be a list" + where(value));
      times.frame_times_ns.reserve(value.size());
      for (const auto& t : value) {
        const auto ns = as_nanos(
            file, t, "frame_times_ns[" + std::to_string(times.frame_times_ns.size()) + "]");
        if (!times.frame_times_ns.empty() && ns < times.frame_times_ns.back()) {
          fail(file, "frame_times_ns decreases at entry " +
                         std::to_string(times.frame_times_ns.size()) + where(t));
        }
        times.frame_times_ns.push_back(ns);
      }
    } else {
      fail(file, "unknown key '" + key + "'" + where(entry.first) +
                     "; expected start_time_ns, frame_times_ns");
    }
  }
  return times;
}

RecordingTimes recording_times(const std::filesystem::path& recording,
                               std::optional<clock::Nanos> start_override_ns) {
  auto times = read_sidecar(recording).value_or(RecordingTimes{});
  if (start_override_ns) times.start_time_ns = *start_override_ns;
  return times;
}

}  // namespace sigtrack::sources

#pragma once
// Paths in config/face.yaml to the bundled data (DATA.md): `$SIG_DATA_DIR/models/x.onnx` or
// `${SIG_DATA_DIR}/...` is under the data folder the program was given (SIG_DATA_DIR, default
// ../shared beside the checkout); any other path is read as the config library reads paths
// (relative to the file that names it, or to the current directory on the command line).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "sigtrack/config/config.hpp"

namespace sigtrack::vision {

inline std::optional<std::filesystem::path> optional_data_path(
    const config::Section& section, std::string_view key, const std::filesystem::path& data_dir) {
  const auto written = section.optional<std::string>(key);
  if (!written) return std::nullopt;
  for (const std::string_view prefix : {"$SIG_DATA_DIR", "${SIG_DATA_DIR}"}) {
    if (written->rfind(prefix, 0) == 0) {
      if (data_dir.empty()) {
        throw section.error(key,
                            "names $SIG_DATA_DIR but no data folder is known (set "
                            "SIG_DATA_DIR or put the data at ../shared)");
      }
      std::string rest = written->substr(prefix.size());
      while (!rest.empty() && rest.front() == '/') rest.erase(0, 1);
      return data_dir / rest;
    }
  }
  return section.optional_path(key);
}

}  // namespace sigtrack::vision

#pragma once
// The scenes in config/scenes/ and the media they need, for the scene and truth tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim::testing {

inline std::filesystem::path source_dir() {
  const char* env = std::getenv("SIGTRACK_SOURCE_DIR");
  return env != nullptr ? std::filesystem::path(env)
                        : std::filesystem::path(SIGTRACK_TEST_SOURCE_DIR);
}

inline std::filesystem::path bundled_scene_path(const std::string& name) {
  return source_dir() / "config/scenes" / name;
}

// Every *.yaml in config/scenes/, sorted, so a new scene cannot be left out of the tests.
inline std::vector<std::string> bundled_scene_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "config/scenes", ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The packaged voices (scripts/setup.sh) and the shared ORL faces (DATA.md).
inline constexpr const char* kVoiceFolders[] = {"en_US_f_Allison", "it_IT_m_Carlo", "fr_CA_f_June",
                                                "ru_RU_f_IvrvoiceRU"};
inline constexpr const char* kMissingMedia =
    "needs the Debian packages asterisk-core-sounds-en-wav, -it-wav, -fr-wav and -ru-wav "
    "(scripts/setup.sh) and ../shared/data/orl_faces (or SIG_DATA_DIR)";

inline bool have_media() {
  for (const char* v : kVoiceFolders)
    if (!std::filesystem::is_directory(std::filesystem::path("/usr/share/asterisk/sounds") / v))
      return false;
  return !default_data_dir().empty() &&
         std::filesystem::is_directory(default_data_dir() / "data/orl_faces");
}

}  // namespace sigtrack::sim::testing

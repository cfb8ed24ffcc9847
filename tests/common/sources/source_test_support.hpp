#pragma once
// Helpers shared by the sources tests: Debian-shipped data (a missing file fails the test with
// the package to install, never skips), scratch folders, and "throws E whose message says X".

#include <gtest/gtest.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "../../support/temp_dir.hpp"

namespace sigtrack::sources::testing {

inline const std::filesystem::path kAlsaSounds = "/usr/share/sounds/alsa";
inline const std::filesystem::path kOpencvData = "/usr/share/doc/opencv-doc/examples/data";

// Use as ASSERT_TRUE(have_debian_file(path, "alsa-utils")).
inline ::testing::AssertionResult have_debian_file(const std::filesystem::path& path,
                                                   std::string_view package) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << path << " is missing: install the Debian package "
                                       << package << " (bash scripts/setup.sh installs it)";
}

// A fresh folder under $TMPDIR, removed with everything in it at the end of the test.
using TempDir = sigtrack::testing::TempDir;

template <typename E, typename F>
::testing::AssertionResult throws_with(F&& f, std::string_view needle) {
  try {
    f();
  } catch (const E& e) {
    if (std::string_view(e.what()).find(needle) != std::string_view::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "message \"" << e.what() << "\" does not contain \"" << needle << "\"";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw another exception type: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw (expected \"" << needle << "\")";
}

}  // namespace sigtrack::sources::testing

#pragma once
// Helpers for the config tests: catching the ConfigError a call throws, and temporary folders.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "../../support/temp_dir.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::config::testing {

// The ConfigError `f` throws; a test failure (and an empty error) if it throws none.
template <class F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", 0, 0, "", "");
}

// A fresh folder under the system's temp dir, removed with the object.
using TempDir = sigtrack::testing::TempDir;

}  // namespace sigtrack::config::testing

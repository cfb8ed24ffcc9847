#pragma once
// The system tests' way of running the project's scripts (scripts/demo.sh, record.sh,
// replay.sh) on this build's executables, on private ports. Header-only; include
// child_process.hpp's dependencies (Boost).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace sigtrack::testing {

namespace fs = std::filesystem;

// The executables: $SIGTRACK_SYSTEM_BIN (a folder holding all eight nodes and the tools, e.g. a
// complete build's bin/) or this build's bin/.
inline fs::path system_bin() {
  const char* d = std::getenv("SIGTRACK_SYSTEM_BIN");
  return d != nullptr ? fs::path(d) : bin_dir();
}

inline fs::path source_dir() {
  const char* d = std::getenv("SIGTRACK_SOURCE_DIR");
  return d != nullptr ? fs::path(d) : fs::path(".");
}

// config/deployment.yaml with every port replaced by a free one and the key file made absolute.
inline fs::path private_deployment(const fs::path& dir) {
  const auto config = source_dir() / "config";
  std::string text = read_file(config / "deployment.yaml");
  std::string out;
  const std::regex port(R"(port:\s*\d+)");
  const auto ports = free_ports(static_cast<std::size_t>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), port), std::sregex_iterator())));
  auto it = std::sregex_iterator(text.begin(), text.end(), port);
  std::size_t last = 0, next = 0;
  for (; it != std::sregex_iterator(); ++it) {
    out += text.substr(last, static_cast<std::size_t>(it->position()) - last);
    out += "port: " + std::to_string(ports[next++]);
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  out += text.substr(last);
  out = std::regex_replace(out, std::regex(R"(key_file:\s*(\S+))"),
                           "key_file: " + (config / "$1").string());
  const auto path = dir / "deployment.yaml";
  std::ofstream(path) << out;
  return path;
}

inline int run_script(const std::string& script, std::vector<std::string> args, const fs::path& dir,
                      const std::string& tag, std::chrono::seconds timeout) {
  args.insert(args.begin(), (source_dir() / "scripts" / script).string());
  ChildProcess p("/bin/bash", args, dir, tag);
  const auto rc = p.wait(timeout);
  if (!rc) {
    p.signal(SIGTERM);  // the scripts stop their nodes on TERM
    p.wait(std::chrono::seconds(20));
  }
  if (!rc || *rc != 0) {
    ADD_FAILURE() << script << " " << (rc ? "exited with " + std::to_string(*rc) : "timed out")
                  << "\n--- stdout\n"
                  << p.out() << "\n--- stderr\n"
                  << p.err();
  }
  return rc.value_or(-1);
}

// Whether the demo's data (the ORL faces under SIG_DATA_DIR, the Asterisk voices) is here; sets
// SIG_DATA_DIR for the scripts.
inline bool demo_data_present() {
  const char* data = std::getenv("SIG_DATA_DIR");
  const fs::path shared = data != nullptr ? fs::path(data) : source_dir().parent_path() / "shared";
  if (!fs::exists(shared / "data" / "orl_faces") ||
      !fs::exists("/usr/share/asterisk/sounds/en_US_f_Allison"))
    return false;
  setenv("SIG_DATA_DIR", shared.c_str(), 1);
  return true;
}

// The first of the system's executables missing from system_bin() ("" if none is).
inline std::string missing_executable() {
  for (const char* exe :
       {"sig-sound", "sig-face", "sig-speaker", "sig-stereo", "sig-association", "sig-attention",
        "sig-motor", "sig-viewer", "sig-bag", "sig-scene", "sig-score"})
    if (!fs::exists(system_bin() / exe)) return (system_bin() / exe).string();
  return "";
}

}  // namespace sigtrack::testing

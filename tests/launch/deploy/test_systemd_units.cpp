// The systemd unit templates of deploy/systemd/, checked by `systemd-analyze verify` (skipped
// where systemd-analyze is not installed). The template is filled in as
// cmake/SigtrackPackaging.cmake does, but pointing at stand-in programs in a temporary bin/
// (verify checks that ExecStart's program exists and is executable).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "child_process.hpp"
#include "sigtrack/config/deployment.hpp"
#include "temp_dir.hpp"

namespace {

using sigtrack::testing::read_file;
using sigtrack::testing::TempDir;
namespace fs = std::filesystem;

const fs::path kSource = LAUNCH_SOURCE_DIR;

std::optional<fs::path> find_systemd_analyze() {
  for (const char* p : {"/usr/bin/systemd-analyze", "/bin/systemd-analyze"}) {
    if (fs::exists(p)) return fs::path(p);
  }
  return std::nullopt;
}

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto pos = text.find(from); pos != std::string::npos; pos = text.find(from, pos + to.size()))
    text.replace(pos, from.size(), to);
  return text;
}

// The units in `dir`, with sig-<node> stand-ins in dir/bin.
void write_units(const TempDir& dir, const std::string& service_text) {
  fs::create_directories(dir / "bin");
  for (const auto node : sigtrack::config::kNodeNames) {
    const auto exe = dir / ("bin/sig-" + std::string(node));
    fs::copy_file(LAUNCH_TEST_CHILD, exe);
  }
  dir.write("sigtrack@.service", service_text);
  fs::copy_file(kSource / "deploy/systemd/sigtrack.target", dir / "sigtrack.target");
}

std::string filled_template(const TempDir& dir) {
  std::string text = read_file(kSource / "deploy/systemd/sigtrack@.service.in");
  text = replace_all(text, "@SIGTRACK_UNIT_BIN_DIR@", (dir / "bin").string());
  text = replace_all(text, "@SIGTRACK_UNIT_CONFIG_DIR@", (kSource / "config").string());
  text = replace_all(text, "@SIGTRACK_UNIT_DOC_DIR@", (kSource / "deploy").string());
  return text;
}

TEST(SystemdUnits, TemplateHasNoPlaceholderLeftAfterFilling) {
  TempDir dir("units");
  const auto text = filled_template(dir);
  EXPECT_EQ(text.find('@' + std::string("SIGTRACK")), std::string::npos);
  // The conventions the unit relies on: node programs are sig-<node>, exit 2 is a
  // configuration error (node_main.hpp) and is not restarted.
  EXPECT_NE(text.find("/sig-%i --name %i --deployment ${SIGTRACK_DEPLOYMENT}"), std::string::npos);
  EXPECT_NE(text.find("RestartPreventExitStatus=2"), std::string::npos);
}

TEST(SystemdUnits, VerifyAcceptsEveryNodeInstanceAndTheTarget) {
  const auto analyze = find_systemd_analyze();
  if (!analyze) GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
  TempDir dir("units");
  write_units(dir, filled_template(dir));
  std::string units;
  for (const auto node : sigtrack::config::kNodeNames) {
    units += " " + (dir / ("sigtrack@" + std::string(node) + ".service")).string();
  }
  units += " " + (dir / "sigtrack.target").string();
  const auto r = run(analyze->string() + " verify" + units);
  EXPECT_EQ(r.status, 0) << r.output;
  // Warnings (unknown keys, bad values) do not change the status: none may name our units.
  EXPECT_EQ(r.output.find("sigtrack"), std::string::npos) << r.output;
}

TEST(SystemdUnits, VerifyCatchesABrokenUnit) {
  // The check above could pass vacuously if verify looked at nothing: a typo and a missing
  // program must be reported.
  const auto analyze = find_systemd_analyze();
  if (!analyze) GTEST_SKIP() << "systemd-analyze is not installed (Debian package systemd)";
  TempDir dir("units-broken");
  std::string text = replace_all(filled_template(dir), "RestartSec=", "RestrtSec=");
  text = replace_all(text, "/sig-%i", "/sig-missing-%i");
  write_units(dir, text);
  const auto r = run(analyze->string() + " verify " + (dir / "sigtrack@sound.service").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("RestrtSec"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sig-missing-sound"), std::string::npos) << r.output;
}

}  // namespace

// sig-scene's event-level settings: config/sim-events.yaml, then the scene's `events:` section,
// then --config FILE and --events.x.y overrides, each layer changing events.siglog; mistakes in
// any of them stop the program (exit 2) with the file, line and key.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sim_tools_test_util.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using sigtrack::testing::ChildProcess;
using sigtrack::testing::TempDir;

struct Result {
  int status = -1;
  std::string err;
};

class SigSceneEvents : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(testing::have_small_scene_media()) << testing::kSmallSceneMedia;
  }

  Result run(const std::string& scene_text, std::vector<std::string> extra = {}) {
    const auto scene = tmp_.write("scene-" + std::to_string(++n_) + ".yaml", scene_text);
    std::vector<std::string> args{"render", scene.string(), "--out", out().string(),
                                  "--skip-video"};
    args.insert(args.end(), extra.begin(), extra.end());
    ChildProcess p("sig-scene", args, tmp_.path(), "run" + std::to_string(n_));
    const auto status = p.wait(60s);
    return {status.value_or(-1), p.err()};
  }
  fs::path out() const { return tmp_ / ("out" + std::to_string(n_)); }

  // Sound events in the last run's event log.
  std::size_t sound_events() const {
    auto reader = eventlog::open_log_reader((out() / "events.siglog").string());
    std::size_t n = 0;
    while (auto r = reader->next()) n += r->type == v1::SOUND_EVENT ? 1 : 0;
    EXPECT_FALSE(reader->error().has_value());
    return n;
  }

  TempDir tmp_{"sig-scene-events"};
  int n_ = 0;
};

constexpr const char* kNoSound = "events:\n  sound: {miss_probability: 1, false_alarm_per_s: 0}\n";

TEST_F(SigSceneEvents, EachLayerChangesTheEvents) {
  // The shipped defaults: the talker is heard (0.8 s of speech, 30 ms cycles, 10 % missed).
  auto r = run(testing::small_scene_yaml());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(sound_events(), 10u);
  // The scene's section silences the sound node.
  r = run(testing::small_scene_yaml(kNoSound));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(sound_events(), 0u);
  // The command line beats the scene.
  r = run(testing::small_scene_yaml(kNoSound),
          {"--events.sound.miss_probability", "0", "--events.sound.split_group_probability", "0"});
  ASSERT_EQ(r.status, 0) << r.err;
  // No misses, no false alarms, no split groups: one event per 30 ms capture while the talker
  // speaks, [0.1, 0.9) s: the captures at 0.12, 0.15, … 0.87 s.
  EXPECT_EQ(sound_events(), 26u);
  // And a --config file's section beats the scene too.
  const auto cfg = tmp_.write("quiet.yaml", kNoSound);
  r = run(testing::small_scene_yaml(), {"--config", cfg.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(sound_events(), 0u);
}

TEST_F(SigSceneEvents, UnknownKeyOnTheCommandLine) {
  const auto r = run(testing::small_scene_yaml(), {"--events.sound.bogus", "1"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("command line"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("events.sound.bogus"), std::string::npos) << r.err;
}

TEST_F(SigSceneEvents, BadValueInTheConfigFileNamesFileAndLine) {
  const auto cfg = tmp_.write("bad.yaml", "events:\n  face:\n    p_correct: 2\n");
  const auto r = run(testing::small_scene_yaml(), {"--config", cfg.string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(cfg.string() + ":3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("events.face.p_correct"), std::string::npos) << r.err;
}

TEST_F(SigSceneEvents, BadKeyInTheScenesSectionNamesSceneAndLine) {
  const std::string text = testing::small_scene_yaml("events:\n  stereo:\n    cycle: 50\n");
  const auto r = run(text);
  EXPECT_EQ(r.status, 2) << r.err;
  const int line =
      1 + static_cast<int>(std::count(
              text.begin(), text.begin() + static_cast<long>(text.find("cycle: 50")), '\n'));
  EXPECT_NE(r.err.find("scene-" + std::to_string(n_) + ".yaml:" + std::to_string(line) + ":"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("events.stereo.cycle"), std::string::npos) << r.err;
}

TEST_F(SigSceneEvents, DefaultsFileComesFromTheConfigDir) {
  // A config dir whose sim-events.yaml switches the sound node off: the defaults are read there.
  tmp_.write("conf/sim-events.yaml", "events:\n  sound: {enabled: false}\n");
  struct Env {
    explicit Env(const fs::path& dir) { ::setenv("SIGTRACK_CONFIG_DIR", dir.c_str(), 1); }
    ~Env() { ::unsetenv("SIGTRACK_CONFIG_DIR"); }
  } env(tmp_ / "conf");
  auto r = run(testing::small_scene_yaml());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(sound_events(), 0u);
  // A broken one stops sig-scene, naming it.
  tmp_.write("conf/sim-events.yaml", "events:\n  sound: {enabled: maybe}\n");
  r = run(testing::small_scene_yaml());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("sim-events.yaml:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("events.sound.enabled"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sigtrack::sim

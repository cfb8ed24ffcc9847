// `sig-scene render` is deterministic for a seed (issue 3): two renders of the same scene with the
// same seed, made in different wall-clock seconds, hold the same files with the same bytes (audio,
// videos and their sidecars, disparity images, truth, motor and event logs); another seed gives
// other noise in the audio and the events, and the same truth.
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>

#include "../../support/child_process.hpp"
#include "../../support/scene_cache.hpp"
#include "../../support/temp_dir.hpp"
#include "sim_tools_test_util.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using sigtrack::testing::ChildProcess;
using sigtrack::testing::TempDir;

// SHA-256 of every file under `dir`, by path relative to it.
std::map<std::string, std::string> hashes(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    out[fs::relative(e.path(), dir).string()] = sigtrack::testing::scene_cache_detail::sha256_hex(
        sigtrack::testing::scene_cache_detail::file_bytes(e.path()));
  }
  return out;
}

void render(const fs::path& scene, const fs::path& out, const TempDir& tmp,
            std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"render", scene.string(), "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  ChildProcess p("sig-scene", args, tmp.path(), out.filename().string());
  ASSERT_EQ(p.wait(60s), 0) << p.err();
}

TEST(RenderDeterminism, SameSeedSameBytesInEveryFile) {
  ASSERT_TRUE(testing::have_small_scene_media()) << testing::kSmallSceneMedia;
  TempDir tmp("sig-scene-determinism");
  const auto scene = tmp.write("scene.yaml", testing::small_scene_yaml());
  const std::time_t first_started = std::time(nullptr);
  render(scene, tmp / "a", tmp);
  // A timestamp of the wall clock in any file (libsndfile's PEAK chunk held one) shows up only if
  // the second render happens in another second: wait for the clock to tick over.
  while (std::time(nullptr) == first_started) std::this_thread::sleep_for(20ms);
  render(scene, tmp / "b", tmp);

  const auto a = hashes(tmp / "a");
  const auto b = hashes(tmp / "b");
  // Everything sig-scene writes is there (video at 10 fps for 1 s: ten disparity images).
  for (const char* f :
       {"audio.wav", "truth.jsonl", "motor.jsonl", "events.siglog", "camera.avi",
        "camera.avi.time.yaml", "stereo_left.avi", "stereo_right.avi", "stereo_left.avi.time.yaml",
        "disparity/000000.png", "disparity/000009.png"})
    EXPECT_TRUE(a.count(f)) << f << " was not written";
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, hash] : a) {
    ASSERT_TRUE(b.count(path)) << path << " only in the first render";
    EXPECT_EQ(hash, b.at(path)) << path << " differs between two renders with the same seed";
  }
}

TEST(RenderDeterminism, OtherSeedOtherNoiseSameTruth) {
  ASSERT_TRUE(testing::have_small_scene_media()) << testing::kSmallSceneMedia;
  TempDir tmp("sig-scene-seed");
  const auto scene = tmp.write("scene.yaml", testing::small_scene_yaml());
  render(scene, tmp / "a", tmp, {"--skip-video"});
  render(scene, tmp / "b", tmp, {"--skip-video", "--seed", "8"});  // the scene's seed is 7
  const auto a = hashes(tmp / "a");
  const auto b = hashes(tmp / "b");
  EXPECT_FALSE(a.count("camera.avi")) << "--skip-video wrote a video";
  // The room noise, reverberation tail and motor noise are drawn from the seed...
  EXPECT_NE(a.at("audio.wav"), b.at("audio.wav"));
  EXPECT_NE(a.at("events.siglog"), b.at("events.siglog"));
  // ...the geometry is not.
  EXPECT_EQ(a.at("truth.jsonl"), b.at("truth.jsonl"));
  EXPECT_EQ(a.at("motor.jsonl"), b.at("motor.jsonl"));
  // And --seed with the scene's own seed is the scene's render.
  render(scene, tmp / "c", tmp, {"--skip-video", "--seed", "7"});
  EXPECT_EQ(hashes(tmp / "c"), a);
}

}  // namespace
}  // namespace sigtrack::sim

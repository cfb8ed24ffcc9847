// tests/support/scene_cache.hpp: a render is made once per key and reused; another seed, other
// options or other scene bytes make another; concurrent callers render a key once; a half-written
// render left by a killed process is never used.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "../../support/scene_cache.hpp"
#include "../../support/temp_dir.hpp"
#include "sim_tools_test_util.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
using sigtrack::testing::SceneCache;
using sigtrack::testing::SceneRender;
using sigtrack::testing::SceneRenderRequest;
using sigtrack::testing::TempDir;

class SceneCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(testing::have_small_scene_media()) << testing::kSmallSceneMedia;
    scene_ = tmp_.write("scene.yaml", testing::small_scene_yaml());
  }
  SceneRenderRequest request(std::optional<std::uint64_t> seed = {}) const {
    return {scene_, seed, {"--skip-video"}};
  }

  TempDir tmp_{"scene-cache"};
  SceneCache cache_{tmp_ / "cache"};  // its own root: the test sees every render it causes
  fs::path scene_;
};

TEST_F(SceneCacheTest, SecondCallReusesTheRender) {
  const SceneRender first = cache_.render(request(7));
  EXPECT_TRUE(first.rendered);
  ASSERT_TRUE(fs::exists(first.dir / "audio.wav"));
  ASSERT_TRUE(fs::exists(first.dir / SceneCache::kMarker));
  const auto marker_time = fs::last_write_time(first.dir / SceneCache::kMarker);
  const auto audio_time = fs::last_write_time(first.dir / "audio.wav");

  const SceneRender second = cache_.render(request(7));
  EXPECT_FALSE(second.rendered);
  EXPECT_EQ(second.dir, first.dir);
  // Not rewritten: the same files, untouched.
  EXPECT_EQ(fs::last_write_time(second.dir / SceneCache::kMarker), marker_time);
  EXPECT_EQ(fs::last_write_time(second.dir / "audio.wav"), audio_time);
}

TEST_F(SceneCacheTest, OtherSeedOptionsOrSceneBytesRenderAgain) {
  const SceneRender base = cache_.render(request(7));
  ASSERT_TRUE(base.rendered);
  const SceneRender other_seed = cache_.render(request(8));
  EXPECT_TRUE(other_seed.rendered);
  EXPECT_NE(other_seed.dir, base.dir);
  // The new seed reached sig-scene: other noise in the audio.
  EXPECT_NE(sigtrack::testing::scene_cache_detail::file_bytes(other_seed.dir / "audio.wav"),
            sigtrack::testing::scene_cache_detail::file_bytes(base.dir / "audio.wav"));
  // The scene's own seed (no --seed) is another request as well.
  EXPECT_TRUE(cache_.render(request()).rendered);
  // Other options.
  EXPECT_TRUE(cache_.render({scene_, 7, {"--skip-video", "--channels", "2"}}).rendered);
  // The same file with other bytes.
  tmp_.write("scene.yaml", testing::small_scene_yaml("events:\n  sound: {enabled: false}\n"));
  const SceneRender edited = cache_.render(request(7));
  EXPECT_TRUE(edited.rendered);
  EXPECT_NE(edited.dir, base.dir);
  // And the first is still a hit.
  tmp_.write("scene.yaml", testing::small_scene_yaml());
  EXPECT_FALSE(cache_.render(request(7)).rendered);
}

TEST_F(SceneCacheTest, SceneTextIsStoredOnceAndRenderedOnce) {
  const auto text = testing::small_scene_yaml();
  EXPECT_EQ(cache_.scene_text_file(text), cache_.scene_text_file(text));
  EXPECT_TRUE(cache_.render_text(text, 7, {"--skip-video"}).rendered);
  EXPECT_FALSE(cache_.render_text(text, 7, {"--skip-video"}).rendered);
}

TEST_F(SceneCacheTest, ConcurrentCallersRenderAKeyOnce) {
  // flock locks belong to open file descriptions, so threads of one process exclude each other
  // like ctest -j's processes do.
  std::atomic<int> rendered{0};
  std::vector<fs::path> dirs(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    threads.emplace_back([&, i] {
      const auto r = cache_.render(request(11));
      dirs[i] = r.dir;
      if (r.rendered) ++rendered;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(rendered.load(), 1);
  for (const auto& d : dirs) {
    EXPECT_EQ(d, dirs[0]);
    EXPECT_TRUE(fs::exists(d / SceneCache::kMarker));
  }
}

TEST_F(SceneCacheTest, HalfWrittenRenderIsNeverUsed) {
  // What a render killed half-way leaves: its temporary folder, and (by hand) a final folder
  // without the marker. Neither counts; both are replaced by a whole render.
  const fs::path final_dir = cache_.entry_dir(request(5));
  fs::create_directories(final_dir);
  std::ofstream(final_dir / "audio.wav") << "half";
  const fs::path stale = final_dir.string() + ".tmp-999999-1";
  fs::create_directories(stale);
  std::ofstream(stale / "audio.wav") << "half";
  const SceneRender r = cache_.render(request(5));
  EXPECT_TRUE(r.rendered);
  EXPECT_EQ(r.dir, final_dir);
  EXPECT_GT(fs::file_size(r.dir / "audio.wav"), 1000u);
  EXPECT_TRUE(fs::exists(r.dir / "truth.jsonl"));
  EXPECT_FALSE(fs::exists(stale));
  // Only the finished render (and the log of its sig-scene run) is left.
  for (const auto& e : fs::directory_iterator(final_dir.parent_path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(SceneCacheTest, FailedRenderLeavesNothingBehind) {
  const auto bad = tmp_.write("bad.yaml", testing::small_scene_yaml("bogus_key: 1\n"));
  const SceneRenderRequest req{bad, 7, {"--skip-video"}};
  EXPECT_THROW(cache_.render(req), std::runtime_error);
  EXPECT_FALSE(fs::exists(cache_.entry_dir(req)));
  for (const auto& e : fs::directory_iterator(cache_.entry_dir(req).parent_path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace sigtrack::sim

// Every scene in config/scenes/ loads, and keeps to the held-out-material rule: faces are ORL
// images 6..10 (1..5 enrol), voice files start after the first 5 minutes of their voice.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bundled_scenes.hpp"
#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim {
namespace {

namespace fs = std::filesystem;
using testing::bundled_scene_names;
using testing::bundled_scene_path;

double duration_s(const fs::path& wav) {
  SF_INFO info{};
  SNDFILE* f = sf_open(wav.c_str(), SFM_READ, &info);
  if (f == nullptr) return -1.0;
  sf_close(f);
  return static_cast<double>(info.frames) / info.samplerate;
}

// Start time of every file of a voice folder in the enrolment order: paths relative to the
// folder, recursively, in byte order.
std::map<fs::path, double> enrolment_start_s(const fs::path& voice_dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(voice_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".wav") {
      files.push_back(fs::relative(e.path(), voice_dir).string());
    }
  }
  std::sort(files.begin(), files.end());
  std::map<fs::path, double> start;
  double t = 0.0;
  for (const auto& f : files) {
    start[voice_dir / f] = t;
    t += duration_s(voice_dir / f);
  }
  return start;
}

class BundledScene : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledScene, LoadsAndUsesHeldOutMaterial) {
  // Missing data is a failure, never a skip (DATA.md): name what to install.
  ASSERT_TRUE(testing::have_media()) << testing::kMissingMedia;
  const Scene s = load_scene(bundled_scene_path(GetParam()));
  EXPECT_GT(s.duration_s, 0.0);
  for (const Person& p : s.people) {
    for (const auto& face : p.face_images) {
      const int index = std::stoi(face.stem().string());
      EXPECT_GE(index, 6) << face << ": ORL images 1..5 are for enrolment";
      EXPECT_LE(index, 10) << face;
    }
    for (const auto& wav : p.voice) {
      const auto starts = enrolment_start_s(wav.parent_path());
      ASSERT_TRUE(starts.count(wav)) << wav;
      EXPECT_GE(starts.at(wav), 300.0) << wav << ": the first 5 minutes are for enrolment";
      EXPECT_GT(duration_s(wav), 0.0) << wav;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledScene, ::testing::ValuesIn(bundled_scene_names()),
                         [](const auto& param_info) {
                           std::string name = fs::path(param_info.param).stem().string();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The listing above found the scenes the issue asks for (an empty folder would test nothing).
TEST(BundledScenes, TheIssuesScenesAreThere) {
  const auto names = bundled_scene_names();
  for (const char* expected :
       {"paper2-two-speakers.yaml", "empty-noisy-room.yaml", "paper1-fig5-two-speakers.yaml",
        "paper1-crossing-talkers.yaml", "paper1-unseen-talkers.yaml", "paper1-four-in-turn.yaml"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
}

}  // namespace
}  // namespace sigtrack::sim

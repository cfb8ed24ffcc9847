// sig-association as a program (issue 8): batch mode on the simulator's event-level log of paper
// 2's scenario (events.siglog in, stream snapshots as JSON lines out), --help, and a bad
// parameter file (exit 2, the file, line and key named).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "../../support/child_process.hpp"
#include "../../support/scene_cache.hpp"
#include "../../support/temp_dir.hpp"
#include "../support/replay.hpp"

namespace sigtrack::association {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Outcome {
  std::optional<int> exit_code;
  std::string out, err;
};

Outcome run(const fs::path& dir, const std::string& tag, const std::vector<std::string>& args) {
  sigtrack::testing::ChildProcess p("sig-association", args, dir, tag);
  Outcome o;
  o.exit_code = p.wait(120s);  // a hang fails here, far under ctest's timeout
  o.out = p.out();
  o.err = p.err();
  return o;
}

fs::path source_dir() { return std::getenv("SIGTRACK_SOURCE_DIR"); }

TEST(SigAssociation, BatchModeOnARenderedScene) {
  const auto render = sigtrack::testing::SceneCache::from_env().render(
      {source_dir() / "config/scenes/paper2-two-speakers.yaml", std::nullopt, {"--skip-video"}});
  sigtrack::testing::TempDir dir("sig-association");
  const fs::path out = dir / "streams.jsonl";
  // The library's settings, as test_association_replay has them: the simulator's event level
  // hears as well while the body turns as at rest, so its events then are kept (the shipped
  // file drops them for sig-sound's two ears; the log line counts them).
  const auto o = run(dir.path(), "batch",
                     {"--input", (render.dir / "events.siglog").string(), "--snapshots-out",
                      out.string(), "--association.stream_formation.sound_motor_noise", "keep"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("end of input"));
  EXPECT_THAT(o.err, HasSubstr(" 0 sound events heard while the motor ran dropped"));
  EXPECT_THAT(o.err, HasSubstr("0 too late"));  // the simulated delays are all under 200 ms

  auto reader = eventlog::open_log_reader(out.string());
  std::vector<v1::StreamSnapshot> snaps;
  while (auto rec = reader->next()) {
    ASSERT_EQ(rec->type, v1::STREAM_SNAPSHOT);
    v1::StreamSnapshot s;
    ASSERT_TRUE(s.ParseFromString(rec->payload));
    snaps.push_back(std::move(s));
  }
  ASSERT_FALSE(reader->error()) << reader->error()->message();
  // One per 100 ms tick over the 20 s scene (plus the ticks finishing the last events).
  EXPECT_GE(snaps.size(), 200U);
  EXPECT_LE(snaps.size(), 206U);
  for (std::size_t i = 1; i < snaps.size(); ++i) {
    EXPECT_EQ(snaps[i].header().capture_time_ns() - snaps[i - 1].header().capture_time_ns(),
              100'000'000);
    EXPECT_EQ(snaps[i].header().sequence(), i + 1);
    EXPECT_EQ(snaps[i].header().node(), "association");
  }
  // The same tracking as the library's replay (test_association_replay), through the program.
  const auto truth = sim::read_truth_jsonl(render.dir / "truth.jsonl");
  const auto r = testing::score_snapshots(snaps, truth);
  std::cout << "[ batch    ] " << sim::score_summary_line(r) << "\n";
  EXPECT_GE(r.mota, 0.78);
  EXPECT_GE(r.idf1, 0.87);
  // Both people end up in an association stream with their name.
  std::set<std::string> named;
  for (const auto& s : snaps)
    for (const auto& st : s.streams())
      if (st.kind() == v1::STREAM_ASSOCIATION && st.labels_size() > 0)
        named.insert(st.labels(0).name());
  EXPECT_TRUE(named.contains("mr_a"));
  EXPECT_TRUE(named.contains("mr_b"));
}

TEST(SigAssociation, HelpNamesTheBatchFlags) {
  sigtrack::testing::TempDir dir("sig-association");
  const auto o = run(dir.path(), "help", {"--help"});
  ASSERT_EQ(o.exit_code, 0);
  EXPECT_THAT(o.out, HasSubstr("--snapshots-out"));
  EXPECT_THAT(o.out, HasSubstr("--input"));
  EXPECT_THAT(o.out, HasSubstr("--motor-log"));
}

TEST(SigAssociation, ABadParameterNamesFileLineAndKey) {
  sigtrack::testing::TempDir dir("sig-association");
  const fs::path cfg = dir / "association.yaml";
  std::ofstream(cfg) << "node:\n  name: association\n  cycle_ms: 100\n"
                        "association:\n  short_term_memory_ms: 2000\n  delay_ms: 2500\n";
  const auto o = run(dir.path(), "badcfg",
                     {"--config", cfg.string(), "--input", "x.siglog", "--snapshots-out",
                      (dir / "o.jsonl").string()});
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_THAT(o.err, HasSubstr("association.yaml:6"));
  EXPECT_THAT(o.err, HasSubstr("delay_ms"));
  // An unknown key (a typo) is an error too.
  std::ofstream(cfg) << "node:\n  name: association\n  cycle_ms: 100\n"
                        "association:\n  dealy_ms: 200\n";
  const auto t = run(dir.path(), "typo", {"--config", cfg.string(), "--input", "x.siglog"});
  EXPECT_EQ(t.exit_code, 2) << t.err;
  EXPECT_THAT(t.err, HasSubstr("dealy_ms"));
}

}  // namespace
}  // namespace sigtrack::association

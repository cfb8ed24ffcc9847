// The adapters (snapshots and sensor events to hypotheses, resampling at truth times) and the
// sig-score command line on a tiny truth and log written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/sim/score_adapters.hpp"

namespace sigtrack::sim {
namespace {

constexpr double kEps = 1e-9;  // sums of a few decimals

v1::Stream* add_stream(v1::StreamSnapshot& s, std::uint64_t id, v1::StreamKind kind, double az,
                       v1::StreamState state = v1::STREAM_ACTIVE) {
  auto* st = s.add_streams();
  st->set_id(id);
  st->set_kind(kind);
  st->set_azimuth_deg(az);
  st->set_state(state);
  return st;
}

std::vector<std::uint64_t> ids(const std::vector<Hypothesis>& h) {
  std::vector<std::uint64_t> out;
  for (const auto& x : h) out.push_back(x.id);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ScoreAdapters, SnapshotExcludesMemberStreams) {
  v1::StreamSnapshot s;
  auto* assoc = add_stream(s, 10, v1::STREAM_ASSOCIATION, 42);
  assoc->add_member_ids(3);
  assoc->add_member_ids(4);
  add_stream(s, 3, v1::STREAM_SOUND, 41);                  // member of 10: not a person of its own
  add_stream(s, 4, v1::STREAM_FACE, 43);                   // member of 10
  add_stream(s, 5, v1::STREAM_SOUND, -60);                 // alone: a hypothesis
  add_stream(s, 6, v1::STREAM_FACE, 0, v1::STREAM_ENDED);  // ended: skipped
  auto* ended = add_stream(s, 11, v1::STREAM_ASSOCIATION, 90, v1::STREAM_ENDED);
  ended->add_member_ids(7);
  add_stream(s, 7, v1::STREAM_STEREO, 91);  // its association ended: it stands alone again
  const auto h = hypotheses_from_snapshot(s);
  EXPECT_EQ(ids(h), (std::vector<std::uint64_t>{5, 7, 10}));
  for (const auto& x : h) {
    if (x.id == 10) {
      EXPECT_DOUBLE_EQ(x.world_azimuth_deg, 42);
    }
  }
}

TEST(ScoreAdapters, SpeakerStreamsAloneHaveNoDirectionToScore) {
  v1::StreamSnapshot s;
  add_stream(s, 3, v1::STREAM_SPEAKER, 0);  // who talks, not where: not a located hypothesis
  add_stream(s, 4, v1::STREAM_SOUND, 30);
  auto* assoc = add_stream(s, 8, v1::STREAM_ASSOCIATION, 31);
  assoc->add_member_ids(9);
  add_stream(s, 9, v1::STREAM_SPEAKER, 0);  // a member: scored through its association
  EXPECT_EQ(ids(hypotheses_from_snapshot(s)), (std::vector<std::uint64_t>{4, 8}));
}

TEST(ScoreAdapters, CountsPerKind) {
  PersonTruth p;
  EXPECT_FALSE(counts_for(p, HypothesisKind::kStreams));  // neither speaking nor visible
  p.speaking = true;
  EXPECT_TRUE(counts_for(p, HypothesisKind::kStreams));
  EXPECT_TRUE(counts_for(p, HypothesisKind::kSound));
  EXPECT_FALSE(counts_for(p, HypothesisKind::kFace));
  p.speaking = false;
  p.face_visible = true;
  p.in_view = true;
  EXPECT_TRUE(counts_for(p, HypothesisKind::kStreams));
  EXPECT_FALSE(counts_for(p, HypothesisKind::kSound));
  EXPECT_TRUE(counts_for(p, HypothesisKind::kStereo));
  p.occluded = true;
  EXPECT_FALSE(counts_for(p, HypothesisKind::kStereo));
  EXPECT_THROW(parse_hypothesis_kind("sonar"), std::invalid_argument);
}

std::vector<TruthFrame> still_truth(int n, double world_az, double yaw = 0.0) {
  std::vector<TruthFrame> out;
  for (int i = 0; i < n; ++i) {
    TruthFrame f;
    f.t_s = i * 0.01;
    f.body_yaw_deg = yaw;
    PersonTruth p;
    p.name = "alice";
    p.world_azimuth_deg = world_az;
    p.body_azimuth_deg = world_az - yaw;
    p.speaking = true;
    f.people.push_back(p);
    out.push_back(f);
  }
  return out;
}

TEST(ScoreAdapters, ResampleUsesLatestObservationWithinStaleness) {
  const auto truth = still_truth(51, 0);  // 0.00 ... 0.50 s
  const std::vector<TimedHypotheses> obs{{0.10, {Hypothesis{1, 0}}}};
  const auto frames = resample(truth, obs, HypothesisKind::kStreams, 0.3);
  ASSERT_EQ(frames.size(), 51u);
  // Frames 0.00-0.09 come before it, 0.10-0.40 within 0.3 s of it (31 frames), 0.41- too old.
  int with = 0;
  for (const auto& f : frames) with += f.hypotheses.empty() ? 0 : 1;
  EXPECT_EQ(with, 31);
  EXPECT_TRUE(frames[9].hypotheses.empty());
  EXPECT_FALSE(frames[10].hypotheses.empty());
  EXPECT_FALSE(frames[40].hypotheses.empty());
  EXPECT_TRUE(frames[41].hypotheses.empty());
  EXPECT_TRUE(frames[0].truth[0].counts);
}

v1::Header header_at(double t_s) {
  v1::Header h;
  h.set_node("test");
  h.set_capture_time_ns(static_cast<std::int64_t>(std::llround(t_s * 1e9)));
  return h;
}

TEST(ScoreAdapters, SensorEventsTurnBodyIntoWorldAzimuth) {
  testing::TempDir dir("score");
  const auto truth = still_truth(20, 50.0, /*yaw=*/20.0);
  const auto path = (dir / "sensors.siglog").string();
  {
    auto w = eventlog::open_log_writer(path);
    v1::SoundEvent a;  // two groups of one sound frame at 0.05 s
    *a.mutable_header() = header_at(0.05);
    a.set_group_id(0);
    auto* c = a.add_candidates();
    c->set_azimuth_deg(30);  // body 30° + yaw 20° = world 50°
    c->set_belief(0.9);
    a.add_candidates()->set_azimuth_deg(-70);  // not the best: ignored
    eventlog::write_event(*w, 1, a);
    v1::SoundEvent b = a;
    b.set_group_id(1);
    b.mutable_candidates(0)->set_azimuth_deg(-100);  // world -80°
    eventlog::write_event(*w, 2, b);
    v1::FaceFrame f;
    *f.mutable_header() = header_at(0.06);
    f.add_faces()->set_azimuth_deg(31);
    eventlog::write_event(*w, 3, f);
    w->close();
  }
  auto reader = eventlog::open_log_reader(path);
  const auto sound = read_observations(*reader, HypothesisKind::kSound, truth);
  ASSERT_EQ(sound.size(), 1u);  // same capture time: one observation
  EXPECT_NEAR(sound[0].t_s, 0.05, kEps);
  ASSERT_EQ(sound[0].hypotheses.size(), 2u);
  EXPECT_EQ(sound[0].hypotheses[0].id, 1u);
  EXPECT_NEAR(sound[0].hypotheses[0].world_azimuth_deg, 50.0, kEps);
  EXPECT_NEAR(sound[0].hypotheses[1].world_azimuth_deg, -80.0, kEps);
  auto reader2 = eventlog::open_log_reader(path);
  const auto face = read_observations(*reader2, HypothesisKind::kFace, truth);
  ASSERT_EQ(face.size(), 1u);
  EXPECT_NEAR(face[0].hypotheses.at(0).world_azimuth_deg, 51.0, kEps);
  // Scored: frames 0.05-0.15 see the sound observation (0.1 s staleness: 11 of 20 frames);
  // alice at 50° is matched there with error 0; -80° is a false positive in each.
  const auto r = score(resample(truth, sound, HypothesisKind::kSound));
  EXPECT_EQ(r.matches, 11u);
  EXPECT_EQ(r.misses, 9u);
  EXPECT_EQ(r.false_positives, 11u);
  EXPECT_NEAR(r.motp_deg, 0.0, kEps);
}

TEST(ScoreCli, ScoresATinyRun) {
  testing::TempDir dir("score-cli");
  // alice speaks at world 40° for 1 s (100 frames). Snapshots every 100 ms: association 10
  // (members 1 and 2) at 42°; a lone stream 5 at -60° only in the snapshot of 0.5 s.
  write_truth_jsonl(dir / "truth.jsonl", still_truth(100, 40.0));
  {
    auto w = eventlog::open_log_writer((dir / "run.siglog").string());
    for (int i = 0; i < 10; ++i) {
      v1::StreamSnapshot s;
      *s.mutable_header() = header_at(i * 0.1);
      auto* a = add_stream(s, 10, v1::STREAM_ASSOCIATION, 42);
      a->add_member_ids(1);
      a->add_member_ids(2);
      add_stream(s, 1, v1::STREAM_SOUND, 41);
      add_stream(s, 2, v1::STREAM_FACE, 43);
      if (i == 5) add_stream(s, 5, v1::STREAM_SOUND, -60);
      eventlog::write_event(*w, i + 1, s);
    }
    w->close();
  }
  testing::ChildProcess p("sig-score",
                          {"--truth", (dir / "truth.jsonl").string(), "--events",
                           (dir / "run.siglog").string(), "--json", (dir / "out.json").string()},
                          dir.path(), "score");
  ASSERT_EQ(p.wait(std::chrono::seconds(20)), 0) << p.err();
  const auto out = p.out();
  // 100 matches at 2° error; stream 5 stands for frames 0.50-0.59: 10 false positives,
  // one false event in 1 s = 60 per minute. MOTA = 1 - 10/100. IDTP 100, IDFP 10: 200/210.
  auto num = [&](const std::string& key) {
    const auto v = testing::field(out, key);
    EXPECT_TRUE(v.has_value()) << key << " missing in:\n" << out;
    return v ? std::stod(*v) : -1e9;
  };
  EXPECT_NEAR(num("mota"), 0.9, 1e-6);  // printed with 6 decimals
  EXPECT_NEAR(num("motp_deg"), 2.0, 1e-6);
  EXPECT_NEAR(num("idf1"), 200.0 / 210.0, 1e-6);
  EXPECT_EQ(num("false_positives"), 10);
  EXPECT_EQ(num("id_switches"), 0);
  EXPECT_NEAR(num("false_events_per_minute"), 60.0, 1e-3);  // frame step from the truth's times
  EXPECT_NE(out.find("alice"), std::string::npos);          // the per-person table
  const auto j = nlohmann::json::parse(testing::read_file(dir / "out.json"));
  EXPECT_EQ(j["clear_mot"]["matches"].get<int>(), 100);
  EXPECT_NEAR(j["people"][0]["coverage"].get<double>(), 1.0, kEps);
}

TEST(ScoreCli, RejectsAnUnknownKind) {
  testing::TempDir dir("score-cli");
  write_truth_jsonl(dir / "truth.jsonl", still_truth(2, 0));
  eventlog::open_log_writer((dir / "run.siglog").string())->close();
  testing::ChildProcess p("sig-score",
                          {"--truth", (dir / "truth.jsonl").string(), "--events",
                           (dir / "run.siglog").string(), "--kind", "sonar"},
                          dir.path(), "bad");
  const auto rc = p.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  EXPECT_NE(*rc, 0);
}

}  // namespace
}  // namespace sigtrack::sim

// sig-speaker as a program (issue 6): train-ubm / enroll / list / remove on a database file,
// batch mode on a recording of another rate, and the bad input of the issue: too little speech
// to enrol (refused saying how much is needed), a corrupt database (a clear error, no crash).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <chrono>
#include <fstream>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "../support/voices.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/speaker/resampler.hpp"

namespace sigtrack::speaker {
namespace {

using namespace std::chrono_literals;
using testing::five_voices;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Outcome {
  std::optional<int> exit_code;
  std::string out, err;
};

Outcome run(const fs::path& dir, const std::string& tag, const std::vector<std::string>& args) {
  sigtrack::testing::ChildProcess p("sig-speaker", args, dir, tag);
  Outcome o;
  o.exit_code = p.wait(120s);  // a hang fails here, far under ctest's timeout
  o.out = p.out();
  o.err = p.err();
  return o;
}

// 16 Gaussians keep the test quick; every command is given the same overrides.
const std::vector<std::string> kSmall = {"--speaker.gmm_components=16", "--log-level=info"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

fs::path voice_dir(std::size_t v) { return testing::kAsteriskSounds / five_voices()[v].folder; }

// A database with three speakers, made once through the program itself.
struct Fixture {
  sigtrack::testing::TempDir dir{"sig-speaker"};
  fs::path db = dir / "speakers.db";
  bool ok = false;
  std::string log;

  Fixture() {
    const auto ubm = run(dir.path(), "ubm",
                         with({"--db", db.string(), "train-ubm", "--max-seconds", "90",
                               voice_dir(0).string(), voice_dir(1).string(), voice_dir(2).string()},
                              kSmall));
    log = ubm.err;
    if (ubm.exit_code != 0) return;
    for (std::size_t v = 0; v < 3; ++v) {
      const auto e = run(dir.path(), "enrol" + std::to_string(v),
                         with({"--db", db.string(), "enroll", "--name", five_voices()[v].name,
                               "--max-seconds", "90", voice_dir(v).string()},
                              kSmall));
      log += e.err;
      if (e.exit_code != 0) return;
    }
    ok = true;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void write_wav(const fs::path& path, const std::vector<float>& interleaved, int channels,
               int rate) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / channels));
  sf_close(f);
}

TEST(SigSpeaker, MakesAndListsADatabase) {
  auto& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const auto o = run(f.dir.path(), "list", {"--db", f.db.string(), "list"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("16 Gaussians x 38 coefficients"));
  EXPECT_THAT(o.out, HasSubstr("3 speakers"));
  for (std::size_t v = 0; v < 3; ++v) EXPECT_THAT(o.out, HasSubstr(five_voices()[v].name));
}

// Batch mode: held-out speech of Carlo at 16 kHz in stereo, events as JSON lines.
TEST(SigSpeaker, BatchModeOnARecordingOfAnotherRate) {
  auto& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const auto files = testing::voice_files(five_voices()[2]);
  std::vector<float> mono;
  for (std::size_t i = 0; i < 8; ++i) {
    const auto x = testing::load(files.test[i]);
    mono.insert(mono.end(), x.begin(), x.end());
  }
  const auto x16 = resample(mono, 8000, 16000);
  std::vector<float> stereo;
  for (const float s : x16) {
    stereo.push_back(s);
    stereo.push_back(s);
  }
  const auto wav = f.dir / "carlo16k.wav";
  write_wav(wav, stereo, 2, 16000);
  const auto events = f.dir / "speakers.jsonl";
  const auto o =
      run(f.dir.path(), "batch",
          {"--db", f.db.string(), "--input", wav.string(), "--events-out", events.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  auto reader = eventlog::open_log_reader(events.string());
  int n = 0, carlo = 0;
  std::uint64_t last_seq = 0;
  while (auto rec = reader->next()) {
    ASSERT_EQ(rec->type, v1::SPEAKER_EVENT);
    const auto msg = eventlog::parse_event(*rec);
    const auto& e = static_cast<const v1::SpeakerEvent&>(*msg);
    EXPECT_EQ(e.header().node(), "speaker");
    EXPECT_GT(e.header().sequence(), last_seq);
    last_seq = e.header().sequence();
    ASSERT_GT(e.speakers_size(), 0);
    ++n;
    for (const auto& s : e.speakers())
      if (s.name() != "unknown") {
        carlo += s.name() == "Carlo" ? 1 : 0;
        break;
      }
  }
  EXPECT_FALSE(reader->error().has_value());
  const double seconds = static_cast<double>(mono.size()) / 8000.0;
  EXPECT_GT(n, static_cast<int>(seconds * 2)) << "decisions every 200 ms while he talks";
  // Models of 16 Gaussians from 90 s: Carlo in most decisions.
  EXPECT_GE(carlo, static_cast<int>(0.8 * n)) << carlo << " of " << n;
}

TEST(SigSpeaker, TooLittleSpeechToEnrolIsRefusedSayingHowMuchIsNeeded) {
  auto& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const auto one = testing::voice_files(five_voices()[3]).test.front();  // a few seconds
  const auto o =
      run(f.dir.path(), "short",
          with({"--db", f.db.string(), "enroll", "--name", "Shorty", one.string()}, kSmall));
  ASSERT_TRUE(o.exit_code.has_value());
  EXPECT_EQ(*o.exit_code, 1);
  EXPECT_THAT(o.err, HasSubstr("too little speech to enrol 'Shorty'"));
  EXPECT_THAT(o.err, HasSubstr("30.0 s needed"));
  const auto l = run(f.dir.path(), "list-after-short", {"--db", f.db.string(), "list"});
  EXPECT_THAT(l.out, ::testing::Not(HasSubstr("Shorty")));
}

TEST(SigSpeaker, ACorruptDatabaseIsAClearError) {
  auto& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const auto bad = f.dir / "corrupt.db";
  fs::copy_file(f.db, bad, fs::copy_options::overwrite_existing);
  fs::resize_file(bad, fs::file_size(bad) / 2);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--db", bad.string(), "list"},
           {"--db", bad.string(), "--input", (voice_dir(0) / "beep.wav").string(), "--events-out",
            (f.dir / "x.jsonl").string()}}) {
    const auto o = run(f.dir.path(), "corrupt", args);
    ASSERT_TRUE(o.exit_code.has_value());
    EXPECT_EQ(*o.exit_code, 1);
    EXPECT_THAT(o.err, HasSubstr(bad.string()));
    EXPECT_THAT(o.err, HasSubstr("truncated"));
  }
  const auto garbage = f.dir / "garbage.db";
  std::ofstream(garbage) << "not a database at all";
  const auto o = run(f.dir.path(), "garbage", {"--db", garbage.string(), "list"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.err, HasSubstr("not a sig-speaker database"));
}

TEST(SigSpeaker, RemoveAndTheRulesOfTheDatabase) {
  auto& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const auto copy = f.dir / "copy.db";
  fs::copy_file(f.db, copy, fs::copy_options::overwrite_existing);
  ASSERT_EQ(run(f.dir.path(), "rm", {"--db", copy.string(), "remove", "--name", "June"}).exit_code,
            0);
  const auto l = run(f.dir.path(), "rm-list", {"--db", copy.string(), "list"});
  EXPECT_THAT(l.out, HasSubstr("2 speakers"));
  EXPECT_THAT(l.out, ::testing::Not(HasSubstr("June")));
  const auto again = run(f.dir.path(), "rm2", {"--db", copy.string(), "remove", "--name", "June"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_THAT(again.err, HasSubstr("has no speaker 'June'"));
  // Enrolling a name twice needs --replace; a new background model under enrolled speakers is
  // refused; enrolling into a database without a background model says what to run first.
  const auto twice = run(
      f.dir.path(), "twice",
      with({"--db", copy.string(), "enroll", "--name", "Carlo", voice_dir(2).string()}, kSmall));
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_THAT(twice.err, HasSubstr("--replace"));
  const auto ubm = run(f.dir.path(), "reubm",
                       with({"--db", copy.string(), "train-ubm", voice_dir(3).string()}, kSmall));
  EXPECT_EQ(ubm.exit_code, 1);
  EXPECT_THAT(ubm.err, HasSubstr("enrolled speakers"));
  const auto fresh = run(
      f.dir.path(), "fresh",
      with({"--db", (f.dir / "new.db").string(), "enroll", "--name", "X", voice_dir(3).string()},
           kSmall));
  EXPECT_EQ(fresh.exit_code, 1);
  EXPECT_THAT(fresh.err, HasSubstr("train-ubm"));
}

TEST(SigSpeaker, HelpNamesTheSubcommands) {
  sigtrack::testing::TempDir dir("sig-speaker-help");
  const auto o = run(dir.path(), "help", {"--help"});
  EXPECT_EQ(o.exit_code, 0);
  for (const char* s : {"enroll", "train-ubm", "list", "remove", "--db", "--input", "--events-out"})
    EXPECT_THAT(o.out, HasSubstr(s));
}

}  // namespace
}  // namespace sigtrack::speaker

// The speaker database file (speaker/models): what is written is read back; every kind of damage
// is a DatabaseError naming the file and the damage, never a crash or a wrong model; writes are
// atomic (temporary file + rename) and leave nothing behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../../support/temp_dir.hpp"
#include "sigtrack/speaker/speaker_database.hpp"

namespace sigtrack::speaker {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

SpeakerDatabase example() {
  SpeakerDatabase db;
  db.feature_signature = "mfcc 8000 Hz, test";
  DiagonalGmm g;
  g.weights = Eigen::VectorXf::Constant(4, 0.25F);
  g.means = Eigen::MatrixXf::Random(4, 3);
  g.variances =
      Eigen::MatrixXf::Constant(4, 3, 0.5F) + 0.1F * Eigen::MatrixXf::Random(4, 3).cwiseAbs();
  db.ubm = g;
  db.ubm_speech_s = 1234.5;
  db.ubm_recordings = 42;
  db.ubm_trained_unix_s = 1700000000;
  for (const char* name : {"Allison", "Carlo"}) {
    EnrolledSpeaker s;
    s.name = name;
    s.means = Eigen::MatrixXf::Random(4, 3);
    s.speech_s = 200.0;
    s.enrolled_unix_s = 1700000100;
    s.sources = {"/data/a", "/data/b.wav"};
    db.speakers.push_back(s);
  }
  return db;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string error_of(const fs::path& p) {
  try {
    (void)read_database(p);
  } catch (const DatabaseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SpeakerDatabase, RoundTripsEverything) {
  testing::TempDir dir("spkdb");
  const auto path = dir / "speakers.db";
  const auto db = example();
  write_database(path, db);
  const auto back = read_database(path);
  EXPECT_EQ(back.feature_signature, db.feature_signature);
  ASSERT_TRUE(back.ubm.has_value());
  EXPECT_EQ(back.ubm->weights, db.ubm->weights);
  EXPECT_EQ(back.ubm->means, db.ubm->means);
  EXPECT_EQ(back.ubm->variances, db.ubm->variances);
  EXPECT_EQ(back.ubm_speech_s, 1234.5);
  EXPECT_EQ(back.ubm_recordings, 42U);
  EXPECT_EQ(back.ubm_trained_unix_s, 1700000000);
  ASSERT_EQ(back.speakers.size(), 2U);
  EXPECT_EQ(back.speakers[1].name, "Carlo");
  EXPECT_EQ(back.speakers[1].means, db.speakers[1].means);
  EXPECT_EQ(back.speakers[1].sources, db.speakers[1].sources);
  EXPECT_EQ(back.speakers[0].speech_s, 200.0);
}

TEST(SpeakerDatabase, StartsWithMagicAndVersion) {
  const auto bytes = encode_database(example());
  ASSERT_GE(bytes.size(), 24U);
  EXPECT_EQ(bytes.substr(0, 8), "SIGSPKDB");
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), kDatabaseFormatVersion);  // little-endian u32
  EXPECT_EQ(bytes[9], 0);
}

TEST(SpeakerDatabase, PutReplacesAndRemoveRemoves) {
  auto db = example();
  EnrolledSpeaker s = db.speakers[0];
  s.speech_s = 99.0;
  EXPECT_TRUE(db.put(s));
  EXPECT_EQ(db.speakers.size(), 2U);
  EXPECT_EQ(db.find("Allison")->speech_s, 99.0);
  s.name = "June";
  EXPECT_FALSE(db.put(s));
  EXPECT_EQ(db.speakers.size(), 3U);
  EXPECT_TRUE(db.remove("Carlo"));
  EXPECT_FALSE(db.remove("Carlo"));
  EXPECT_EQ(db.find("Carlo"), nullptr);
}

TEST(SpeakerDatabase, MissingFileNamesIt) {
  testing::TempDir dir("spkdb");
  const auto msg = error_of(dir / "nope.db");
  EXPECT_THAT(msg, HasSubstr("nope.db"));
  EXPECT_THAT(msg, HasSubstr("No such file"));
}

TEST(SpeakerDatabase, DamageIsAClearErrorNamingTheFile) {
  testing::TempDir dir("spkdb");
  const auto path = dir / "speakers.db";
  const auto good = encode_database(example());
  struct Case {
    std::string what;
    std::string bytes;
    std::string expect;
  };
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  std::string newer = good;
  newer[8] = static_cast<char>(kDatabaseFormatVersion + 1);
  const std::vector<Case> cases = {
      {"empty", "", "not a sig-speaker database"},
      {"another file", "RIFF....WAVEfmt and so on, long enough", "not a sig-speaker database"},
      {"truncated", good.substr(0, good.size() - 10), "truncated"},
      {"header only", good.substr(0, 24), "truncated"},
      {"trailing junk", good + "xx", "damaged"},
      {"a flipped bit", flipped, "checksum"},
      {"a newer format", newer, "version"},
  };
  for (const auto& c : cases) {
    spit(path, c.bytes);
    const auto msg = error_of(path);
    EXPECT_THAT(msg, HasSubstr(path.string())) << c.what;
    EXPECT_THAT(msg, HasSubstr(c.expect)) << c.what << ": " << msg;
  }
}

// Random damage anywhere: always a DatabaseError or a database that validates, never a crash.
TEST(SpeakerDatabase, RandomDamageNeverCrashes) {
  const auto good = encode_database(example());
  std::mt19937 rng(9);
  for (int i = 0; i < 2000; ++i) {
    std::string b = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) b[rng() % b.size()] = static_cast<char>(rng());
    if (rng() % 3 == 0) b.resize(rng() % b.size());
    try {
      const auto db = decode_database(b, "fuzz");
      db.validate("fuzz");
    } catch (const DatabaseError&) {
    }
  }
}

// A payload that parses but holds impossible models (the CRC is right: made on purpose).
TEST(SpeakerDatabase, ImpossibleModelsAreRefused) {
  auto db = example();
  db.ubm->weights(0) = -1.0F;
  EXPECT_THROW((void)encode_database(db), DatabaseError);
  auto twice = example();
  twice.speakers[1].name = "Allison";
  try {
    (void)encode_database(twice);
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'Allison' twice"));
  }
  auto shape = example();
  shape.speakers[0].means = Eigen::MatrixXf::Zero(5, 3);
  EXPECT_THROW((void)encode_database(shape), DatabaseError);
}

TEST(SpeakerDatabase, WriteReplacesAtomicallyAndLeavesNoTemporaryFile) {
  testing::TempDir dir("spkdb");
  const auto path = dir / "speakers.db";
  auto db = example();
  write_database(path, db);
  const auto first = slurp(path);
  db.speakers.pop_back();
  write_database(path, db);
  EXPECT_NE(slurp(path), first);
  EXPECT_EQ(read_database(path).speakers.size(), 1U);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(e.path().filename(), "speakers.db");
  }
  EXPECT_EQ(files, 1);
}

TEST(SpeakerDatabase, AFailedWriteLeavesTheOldFile) {
  testing::TempDir dir("spkdb");
  const auto path = dir / "speakers.db";
  write_database(path, example());
  const auto before = slurp(path);
  // A folder where the file should go cannot be replaced by rename: the write fails cleanly.
  const auto blocked = dir / "blocked.db";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(write_database(blocked, example()), DatabaseError);
  EXPECT_TRUE(fs::is_directory(blocked / "inside"));
  EXPECT_THROW(write_database(dir / "no" / "such" / "dir.db", example()), DatabaseError);
  EXPECT_EQ(slurp(path), before);
}

}  // namespace
}  // namespace sigtrack::speaker

// The face database file: round trip, revisions, atomic replacement (a failed save leaves the old
// file), and every kind of damage reported with the file and what is wrong.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/crc.hpp>
#include <fstream>
#include <iterator>
#include <thread>

#include "sigtrack/vision/face_database.hpp"
#include "temp_dir.hpp"

namespace sigtrack::vision {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

cv::Mat crop(int seed, int w = 46, int h = 56) {
  cv::Mat c(h, w, CV_8UC1);
  cv::setRNGSeed(seed);
  cv::randu(c, 0, 256);
  return c;
}

FaceDatabase sample_db() {
  FaceDatabase db;
  db.crop_width_px = 46;
  db.crop_height_px = 56;
  db.crop_description = "eyes 0.36 apart on row 0.42";
  db.add("Ann", crop(1));
  db.add("Ann", crop(2));
  db.add("Bob", crop(3));
  return db;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& b) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
}

std::string error_of(const fs::path& p) {
  try {
    (void)load_face_database(p);
  } catch (const FaceDatabaseError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FaceDatabase, RoundTripsPeopleCropsAndRevision) {
  sigtrack::testing::TempDir dir("facedb");
  auto db = sample_db();
  save_next_revision(db, dir / "faces.db");
  EXPECT_EQ(db.revision, 1u);
  save_next_revision(db, dir / "faces.db");
  const auto back = load_face_database(dir / "faces.db");
  EXPECT_EQ(back.revision, 2u);
  EXPECT_EQ(back.crop_description, db.crop_description);
  ASSERT_EQ(back.people.size(), 2u);
  EXPECT_EQ(back.people[0].name, "Ann");
  ASSERT_EQ(back.people[0].crops.size(), 2u);
  EXPECT_TRUE(same(back.people[0].crops[1], crop(2)));
  EXPECT_TRUE(same(back.find("Bob")->crops[0], crop(3)));
  EXPECT_EQ(back.crops(), 3u);
  // Only the database is left in the folder: the temporary file was renamed over it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(FaceDatabase, AFailedSaveLeavesTheOldFile) {
  sigtrack::testing::TempDir dir("facedb");
  auto db = sample_db();
  save_next_revision(db, dir / "faces.db");
  const std::string before = bytes_of(dir / "faces.db");
  // A database that cannot be written (a crop of the wrong size) fails before anything is
  // touched...
  auto bad = db;
  bad.people[0].crops.push_back(crop(9, 10, 10));
  EXPECT_THROW(save_face_database(bad, dir / "faces.db"), std::invalid_argument);
  EXPECT_EQ(bytes_of(dir / "faces.db"), before);
  // ...and one whose temporary file cannot be made (the folder is a file) too.
  dir.write("not-a-folder", "x");
  EXPECT_THROW(save_face_database(db, dir / "not-a-folder" / "faces.db"), FaceDatabaseError);
  EXPECT_EQ(bytes_of(dir / "faces.db"), before);
}

TEST(FaceDatabase, RemovesPeople) {
  auto db = sample_db();
  EXPECT_TRUE(db.remove("Ann"));
  EXPECT_FALSE(db.remove("Ann"));
  ASSERT_EQ(db.people.size(), 1u);
  EXPECT_EQ(db.people[0].name, "Bob");
}

TEST(FaceDatabase, RefusesBadNamesAndCrops) {
  auto db = sample_db();
  EXPECT_THROW(db.add("", crop(1)), std::invalid_argument);
  EXPECT_THROW(db.add("unknown", crop(1)), std::invalid_argument) << "reserved";
  EXPECT_THROW(db.add("a\nb", crop(1)), std::invalid_argument);
  EXPECT_THROW(db.add(std::string(300, 'x'), crop(1)), std::invalid_argument);
  EXPECT_THROW(db.add("Cy", crop(1, 40, 56)), std::invalid_argument);
  cv::Mat colour(56, 46, CV_8UC3);
  EXPECT_THROW(db.add("Cy", colour), std::invalid_argument);
  EXPECT_NO_THROW(db.add("Zoë Ödegaard", crop(1))) << "UTF-8 names";
}

TEST(FaceDatabase, DamageIsReportedWithTheFileAndWhat) {
  sigtrack::testing::TempDir dir("facedb");
  auto db = sample_db();
  save_face_database(db, dir / "faces.db");
  const std::string good = bytes_of(dir / "faces.db");

  EXPECT_THAT(error_of(dir / "missing.db"), HasSubstr("does not exist"));

  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x40);
  write_bytes(dir / "flipped.db", flipped);
  EXPECT_THAT(error_of(dir / "flipped.db"), HasSubstr("CRC-32"));
  EXPECT_THAT(error_of(dir / "flipped.db"), HasSubstr("flipped.db"));

  write_bytes(dir / "truncated.db", good.substr(0, good.size() - 100));
  EXPECT_THAT(error_of(dir / "truncated.db"), HasSubstr("damaged"));

  write_bytes(dir / "text.db", "name: Ann\n");
  EXPECT_THAT(error_of(dir / "text.db"), HasSubstr("not a face database"));

  // A well-formed file of another format version (its checksum is right).
  std::string future = good.substr(0, good.size() - 4);
  future[8] = 9;
  boost::crc_32_type crc;
  crc.process_bytes(future.data(), future.size());
  const std::uint32_t c = crc.checksum();
  for (int i = 0; i < 4; ++i) future.push_back(static_cast<char>((c >> (8 * i)) & 0xff));
  write_bytes(dir / "future.db", future);
  EXPECT_THAT(error_of(dir / "future.db"), HasSubstr("format version 9"));
  // A torn header is damage, whatever its version field says.
  std::string torn = good;
  torn[8] = 9;
  write_bytes(dir / "torn.db", torn);
  EXPECT_THAT(error_of(dir / "torn.db"), HasSubstr("CRC-32"));

  write_bytes(dir / "empty.db", "");
  EXPECT_THAT(error_of(dir / "empty.db"), HasSubstr("not a face database"));
}

TEST(FaceDatabase, FileStampChangesWhenTheFileIsReplaced) {
  sigtrack::testing::TempDir dir("facedb");
  EXPECT_FALSE(file_stamp(dir / "faces.db").has_value());
  auto db = sample_db();
  save_next_revision(db, dir / "faces.db");
  const auto a = file_stamp(dir / "faces.db");
  ASSERT_TRUE(a.has_value());
  db.add("Cy", crop(4));
  save_next_revision(db, dir / "faces.db");
  EXPECT_NE(file_stamp(dir / "faces.db"), a) << "bigger, and written later";
}

TEST(FaceDatabaseLock, SerialisesTools) {
  sigtrack::testing::TempDir dir("facedb");
  std::atomic<int> inside{0};
  std::atomic<bool> overlap{false};
  const auto work = [&] {
    for (int i = 0; i < 20; ++i) {
      const FaceDatabaseLock lock(dir / "faces.db");
      if (inside.fetch_add(1) != 0) overlap = true;
      std::this_thread::yield();
      inside.fetch_sub(1);
    }
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  EXPECT_FALSE(overlap.load());
}

}  // namespace
}  // namespace sigtrack::vision

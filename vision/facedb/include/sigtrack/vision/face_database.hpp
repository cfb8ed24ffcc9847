#pragma once
// The database of enrolled people (issue 5, "Face database"): each person's aligned crops, in a
// versioned binary file written atomically (a temporary file in the same folder, fsync, rename,
// fsync of the folder), so a crash leaves either the old or the new file, never a torn one.
// The model is not stored: it is rebuilt from the crops when the file is loaded (FaceIdentifier::
// rebuild), so a database outlives changes to the learning settings.
//
// File layout (all integers little-endian):
//   offset 0   8 bytes  magic "SIGFACDB"
//   offset 8   u32      format version (kFaceDatabaseVersion)
//   offset 12  u64      revision: +1 on every save (the running node reloads when it changes)
//   offset 20  u32 u32  crop width, height (pixels)
//   offset 28  string   crop description (the alignment settings the crops were made with)
//              u32      number of people, then per person:
//                         string name; u32 number of crops; each crop width*height bytes (8-bit
//                         grey, row by row)
//   last 4     u32      CRC-32 (zlib polynomial) of every byte before it
// A string is a u32 byte count and that many bytes of UTF-8.

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sigtrack::vision {

inline constexpr std::uint32_t kFaceDatabaseVersion = 1;
// The name a face that matches nobody is reported with; nobody can be enrolled under it.
inline constexpr const char* kUnknownName = "unknown";

// A missing, unreadable, corrupt or incompatible database: the message names the file and, for
// damage, the byte offset.
class FaceDatabaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EnrolledPerson {
  std::string name;
  std::vector<cv::Mat> crops;  // CV_8UC1, the database's crop size
};

struct FaceDatabase {
  int crop_width_px = 0;
  int crop_height_px = 0;
  std::string crop_description;
  std::uint64_t revision = 0;
  std::vector<EnrolledPerson> people;

  const EnrolledPerson* find(const std::string& name) const;
  // Adds a crop (a new name is a new person); throws std::invalid_argument for a bad name or a
  // crop of another size or type.
  void add(const std::string& name, const cv::Mat& crop);
  // Removes a person; false if there was nobody of that name.
  bool remove(const std::string& name);
  std::size_t crops() const;
};

// Empty or over-long names, control characters and the reserved "unknown" are refused.
void check_person_name(const std::string& name);

FaceDatabase load_face_database(const std::filesystem::path& path);
// Writes atomically; `db.revision` is written as given (save_next_revision increments it).
void save_face_database(const FaceDatabase& db, const std::filesystem::path& path);
// Bumps the revision and saves.
void save_next_revision(FaceDatabase& db, const std::filesystem::path& path);

// What identifies a database file's state cheaply (the node polls it): size and mtime.
struct FileStamp {
  std::uintmax_t size = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileStamp&) const = default;
};
std::optional<FileStamp> file_stamp(const std::filesystem::path& path);

// An exclusive lock (flock on "<path>.lock") held while a tool reads, changes and writes the
// database, so two tools enrolling at once do not lose each other's people.
class FaceDatabaseLock {
 public:
  explicit FaceDatabaseLock(const std::filesystem::path& db_path);
  ~FaceDatabaseLock();
  FaceDatabaseLock(const FaceDatabaseLock&) = delete;
  FaceDatabaseLock& operator=(const FaceDatabaseLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace sigtrack::vision

#include "sigtrack/vision/face_database.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <boost/crc.hpp>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace sigtrack::vision {
namespace {

constexpr std::array<char, 8> kMagic{'S', 'I', 'G', 'F', 'A', 'C', 'D', 'B'};
// Bounds that no real database reaches: a length beyond them is damage, not a reason to
// allocate gigabytes.
constexpr std::uint32_t kMaxNameBytes = 255;
constexpr std::uint32_t kMaxDescriptionBytes = 4096;
constexpr std::uint32_t kMaxCropSide_px = 4096;

std::uint32_t crc32(const char* data, std::size_t n) {
  boost::crc_32_type crc;
  crc.process_bytes(data, n);
  return crc.checksum();
}

class Writer {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    out_.insert(out_.end(), c, c + n);
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  std::string& data() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& data, std::size_t end, const std::filesystem::path& path)
      : data_(data), end_(end), path_(path) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw FaceDatabaseError("face database '" + path_.string() + "' is damaged at byte " +
                            std::to_string(pos_) + ": " + what);
  }
  const char* take(std::size_t n, const char* what) {
    if (n > end_ - pos_) fail(std::string("truncated (") + what + ")");
    const char* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::uint32_t u32(const char* what) {
    const auto* p = reinterpret_cast<const unsigned char*>(take(4, what));
    return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
           (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  }
  std::uint64_t u64(const char* what) {
    const std::uint64_t lo = u32(what);
    const std::uint64_t hi = u32(what);
    return lo | (hi << 32);
  }
  std::string str(std::uint32_t max_bytes, const char* what) {
    const std::uint32_t n = u32(what);
    if (n > max_bytes) fail(std::string(what) + " claims " + std::to_string(n) + " bytes");
    const char* p = take(n, what);
    return std::string(p, n);
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return end_ - pos_; }

 private:
  const std::string& data_;
  std::size_t end_;
  std::size_t pos_ = 0;
  const std::filesystem::path& path_;
};

void check_crop(const cv::Mat& crop, int w, int h) {
  if (crop.type() != CV_8UC1 || crop.cols != w || crop.rows != h) {
    throw std::invalid_argument("face database: crops are 8-bit grey " + std::to_string(w) + "x" +
                                std::to_string(h) + "; got " + std::to_string(crop.cols) + "x" +
                                std::to_string(crop.rows) + " with " +
                                std::to_string(crop.channels()) + " channels");
  }
}

[[noreturn]] void throw_errno(const std::string& what, const std::filesystem::path& p) {
  throw FaceDatabaseError("face database '" + p.string() + "': " + what + ": " +
                          std::strerror(errno));
}

}  // namespace

void check_person_name(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("a person's name must not be empty");
  if (name.size() > kMaxNameBytes) {
    throw std::invalid_argument("a person's name is at most " + std::to_string(kMaxNameBytes) +
                                " bytes");
  }
  if (name == kUnknownName) {
    throw std::invalid_argument(std::string("'") + kUnknownName +
                                "' is reserved for faces that match nobody");
  }
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      throw std::invalid_argument("a person's name must not contain control characters");
    }
  }
}

const EnrolledPerson* FaceDatabase::find(const std::string& name) const {
  for (const auto& p : people) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

void FaceDatabase::add(const std::string& name, const cv::Mat& crop) {
  check_person_name(name);
  check_crop(crop, crop_width_px, crop_height_px);
  for (auto& p : people) {
    if (p.name == name) {
      p.crops.push_back(crop.clone());
      return;
    }
  }
  people.push_back({name, {crop.clone()}});
}

bool FaceDatabase::remove(const std::string& name) {
  const auto it = std::find_if(people.begin(), people.end(),
                               [&](const EnrolledPerson& p) { return p.name == name; });
  if (it == people.end()) return false;
  people.erase(it);
  return true;
}

std::size_t FaceDatabase::crops() const {
  std::size_t n = 0;
  for (const auto& p : people) n += p.crops.size();
  return n;
}

FaceDatabase load_face_database(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      throw FaceDatabaseError("face database '" + path.string() + "' does not exist");
    }
    throw FaceDatabaseError("face database '" + path.string() + "' cannot be read");
  }
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FaceDatabaseError("face database '" + path.string() + "': read error");
  if (data.size() < kMagic.size() + 4 || !std::equal(kMagic.begin(), kMagic.end(), data.begin())) {
    throw FaceDatabaseError("face database '" + path.string() +
                            "' is not a face database (no SIGFACDB header)");
  }
  const std::size_t body = data.size() - 4;
  Reader crc_reader(data, data.size(), path);
  (void)crc_reader.take(body, "checksum");
  const std::uint32_t stored_crc = crc_reader.u32("checksum");
  Reader r(data, body, path);
  (void)r.take(kMagic.size(), "magic");
  const std::uint32_t version = r.u32("format version");
  const bool intact = crc32(data.data(), body) == stored_crc;
  if (!intact) {
    throw FaceDatabaseError("face database '" + path.string() +
                            "' is damaged: its CRC-32 does not match (the file was changed or "
                            "truncated after it was written)");
  }
  if (version != kFaceDatabaseVersion) {
    throw FaceDatabaseError("face database '" + path.string() + "' has format version " +
                            std::to_string(version) + "; this program reads version " +
                            std::to_string(kFaceDatabaseVersion));
  }
  FaceDatabase db;
  db.revision = r.u64("revision");
  const std::uint32_t w = r.u32("crop width");
  const std::uint32_t h = r.u32("crop height");
  if (w == 0 || h == 0 || w > kMaxCropSide_px || h > kMaxCropSide_px) {
    r.fail("crop size " + std::to_string(w) + "x" + std::to_string(h));
  }
  db.crop_width_px = static_cast<int>(w);
  db.crop_height_px = static_cast<int>(h);
  db.crop_description = r.str(kMaxDescriptionBytes, "crop description");
  const std::uint32_t people = r.u32("number of people");
  const std::size_t crop_bytes = static_cast<std::size_t>(w) * h;
  for (std::uint32_t i = 0; i < people; ++i) {
    EnrolledPerson person;
    person.name = r.str(kMaxNameBytes, "name");
    const std::uint32_t n = r.u32("number of crops");
    if (static_cast<std::size_t>(n) * crop_bytes > r.remaining()) {
      r.fail("person '" + person.name + "' claims " + std::to_string(n) + " crops");
    }
    for (std::uint32_t k = 0; k < n; ++k) {
      const char* p = r.take(crop_bytes, "crop");
      cv::Mat crop(db.crop_height_px, db.crop_width_px, CV_8UC1);
      std::memcpy(crop.data, p, crop_bytes);
      person.crops.push_back(std::move(crop));
    }
    db.people.push_back(std::move(person));
  }
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " bytes after the last person");
  return db;
}

void save_face_database(const FaceDatabase& db, const std::filesystem::path& path) {
  Writer w;
  w.bytes(kMagic.data(), kMagic.size());
  w.u32(kFaceDatabaseVersion);
  w.u64(db.revision);
  w.u32(static_cast<std::uint32_t>(db.crop_width_px));
  w.u32(static_cast<std::uint32_t>(db.crop_height_px));
  w.str(db.crop_description);
  w.u32(static_cast<std::uint32_t>(db.people.size()));
  for (const auto& p : db.people) {
    w.str(p.name);
    w.u32(static_cast<std::uint32_t>(p.crops.size()));
    for (const auto& c : p.crops) {
      check_crop(c, db.crop_width_px, db.crop_height_px);
      const cv::Mat cont = c.isContinuous() ? c : c.clone();
      w.bytes(cont.data, cont.total());
    }
  }
  w.u32(crc32(w.data().data(), w.data().size()));

  // temp file in the same folder, fsync, rename over, fsync the folder (POSIX atomic replace).
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::filesystem::path tmp =
      dir / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_errno("cannot create " + tmp.string(), path);
  const std::string& bytes = w.data();
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = e;
      throw_errno("cannot write " + tmp.string(), path);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    errno = e;
    throw_errno("cannot flush " + tmp.string(), path);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    errno = e;
    throw_errno("cannot rename " + tmp.string() + " over it", path);
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // the rename itself reaches the disk
    ::close(dfd);
  }
}

void save_next_revision(FaceDatabase& db, const std::filesystem::path& path) {
  ++db.revision;
  save_face_database(db, path);
}

std::optional<FileStamp> file_stamp(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileStamp{
      static_cast<std::uintmax_t>(st.st_size),
      static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
}

FaceDatabaseLock::FaceDatabaseLock(const std::filesystem::path& db_path) {
  const std::string lock = db_path.string() + ".lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_errno("cannot open the lock file " + lock, db_path);
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno != EINTR) {
      const int e = errno;
      ::close(fd_);
      errno = e;
      throw_errno("cannot lock " + lock, db_path);
    }
  }
}

FaceDatabaseLock::~FaceDatabaseLock() {
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

}  // namespace sigtrack::vision

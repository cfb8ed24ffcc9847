#include "sigtrack/speaker/speaker_database.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/crc.hpp>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "sigtrack/speaker/proto/speaker_db.pb.h"

namespace sigtrack::speaker {

namespace {

constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;
// No real database comes near this (a model of 1024 x 60 floats is 240 kB); a larger length
// field is damage, not a reason to allocate gigabytes.
constexpr std::uint64_t kMaxPayloadBytes = 1ULL << 30;

std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

template <typename T>
void put_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
}

template <typename T>
T get_le(std::string_view in, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return static_cast<T>(v);
}

void to_proto(const Eigen::MatrixXf& m, google::protobuf::RepeatedField<float>* out) {
  out->Reserve(static_cast<int>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out->Add(m(r, c));
}

Eigen::MatrixXf from_proto(const google::protobuf::RepeatedField<float>& in, std::uint32_t rows,
                           std::uint32_t cols, std::string_view where, const std::string& what) {
  if (static_cast<std::uint64_t>(in.size()) != static_cast<std::uint64_t>(rows) * cols)
    throw DatabaseError(std::string(where) + ": " + what + " has " + std::to_string(in.size()) +
                        " values, expected " + std::to_string(rows) + " x " + std::to_string(cols));
  Eigen::MatrixXf m(rows, cols);
  for (std::uint32_t r = 0; r < rows; ++r)
    for (std::uint32_t c = 0; c < cols; ++c) m(r, c) = in.Get(static_cast<int>(r * cols + c));
  return m;
}

}  // namespace

const EnrolledSpeaker* SpeakerDatabase::find(std::string_view name) const {
  for (const auto& s : speakers)
    if (s.name == name) return &s;
  return nullptr;
}

bool SpeakerDatabase::put(EnrolledSpeaker speaker) {
  for (auto& s : speakers) {
    if (s.name == speaker.name) {
      s = std::move(speaker);
      return true;
    }
  }
  speakers.push_back(std::move(speaker));
  return false;
}

bool SpeakerDatabase::remove(std::string_view name) {
  const auto before = speakers.size();
  std::erase_if(speakers, [&](const EnrolledSpeaker& s) { return s.name == name; });
  return speakers.size() != before;
}

void SpeakerDatabase::validate(std::string_view where) const {
  const std::string w(where);
  if (ubm) {
    try {
      ubm->validate();
    } catch (const std::invalid_argument& e) {
      throw DatabaseError(w + ": background model: " + e.what());
    }
  }
  if (!speakers.empty() && !ubm)
    throw DatabaseError(w + ": " + std::to_string(speakers.size()) +
                        " speakers but no background model");
  std::set<std::string> names;
  for (const auto& s : speakers) {
    if (s.name.empty()) throw DatabaseError(w + ": a speaker without a name");
    if (!names.insert(s.name).second) throw DatabaseError(w + ": speaker '" + s.name + "' twice");
    if (s.means.rows() != ubm->means.rows() || s.means.cols() != ubm->means.cols())
      throw DatabaseError(w + ": speaker '" + s.name + "' has means " +
                          std::to_string(s.means.rows()) + " x " + std::to_string(s.means.cols()) +
                          ", the background model " + std::to_string(ubm->means.rows()) + " x " +
                          std::to_string(ubm->means.cols()));
    if (!s.means.allFinite())
      throw DatabaseError(w + ": speaker '" + s.name + "' has a mean that is not finite");
  }
}

std::string encode_database(const SpeakerDatabase& db) {
  db.validate("database to write");
  db::Database p;
  p.set_feature_signature(db.feature_signature);
  if (db.ubm) {
    auto* g = p.mutable_ubm();
    g->set_components(static_cast<std::uint32_t>(db.ubm->components()));
    g->set_dims(static_cast<std::uint32_t>(db.ubm->dims()));
    for (Eigen::Index j = 0; j < db.ubm->weights.size(); ++j) g->add_weights(db.ubm->weights(j));
    to_proto(db.ubm->means, g->mutable_means());
    to_proto(db.ubm->variances, g->mutable_variances());
  }
  p.set_ubm_speech_s(db.ubm_speech_s);
  p.set_ubm_recordings(db.ubm_recordings);
  p.set_ubm_trained_unix_s(db.ubm_trained_unix_s);
  for (const auto& s : db.speakers) {
    auto* q = p.add_speakers();
    q->set_name(s.name);
    to_proto(s.means, q->mutable_means());
    q->set_speech_s(s.speech_s);
    q->set_enrolled_unix_s(s.enrolled_unix_s);
    for (const auto& src : s.sources) q->add_sources(src);
  }
  std::string payload;
  if (!p.SerializeToString(&payload)) throw DatabaseError("cannot serialise the speaker database");
  std::string out(kDatabaseMagic);
  put_le<std::uint32_t>(out, kDatabaseFormatVersion);
  put_le<std::uint32_t>(out, crc32(payload));
  put_le<std::uint64_t>(out, payload.size());
  out += payload;
  return out;
}

SpeakerDatabase decode_database(std::string_view bytes, std::string_view where) {
  const std::string w(where);
  if (bytes.size() < kHeaderBytes || bytes.substr(0, kDatabaseMagic.size()) != kDatabaseMagic)
    throw DatabaseError(w + ": not a sig-speaker database (it does not start with \"" +
                        std::string(kDatabaseMagic) + "\")");
  const auto version = get_le<std::uint32_t>(bytes, 8);
  const auto crc = get_le<std::uint32_t>(bytes, 12);
  const auto length = get_le<std::uint64_t>(bytes, 16);
  if (version == 0 || version > kDatabaseFormatVersion)
    throw DatabaseError(w + ": database format version " + std::to_string(version) +
                        "; this sig-speaker reads version " +
                        std::to_string(kDatabaseFormatVersion) + " (made by a newer sig-speaker?)");
  const auto have = bytes.size() - kHeaderBytes;
  if (length > kMaxPayloadBytes || length != have)
    throw DatabaseError(w + ": damaged: the header announces " + std::to_string(length) +
                        " bytes of models, the file holds " + std::to_string(have) +
                        (length > have ? " (truncated)" : ""));
  const auto payload = bytes.substr(kHeaderBytes);
  if (crc32(payload) != crc)
    throw DatabaseError(w + ": damaged: the checksum (CRC-32) of its models does not match");
  db::Database p;
  if (!p.ParseFromArray(payload.data(), static_cast<int>(payload.size())))
    throw DatabaseError(w + ": damaged: its models do not parse");
  SpeakerDatabase db;
  db.feature_signature = p.feature_signature();
  if (p.has_ubm()) {
    const auto& g = p.ubm();
    if (g.components() == 0 || g.dims() == 0 || g.components() > 1'000'000 || g.dims() > 10'000)
      throw DatabaseError(w + ": background model of " + std::to_string(g.components()) + " x " +
                          std::to_string(g.dims()) + " is impossible");
    DiagonalGmm ubm;
    ubm.weights = from_proto(g.weights(), g.components(), 1, where, "the background weights");
    ubm.means = from_proto(g.means(), g.components(), g.dims(), where, "the background means");
    ubm.variances =
        from_proto(g.variances(), g.components(), g.dims(), where, "the background variances");
    db.ubm = std::move(ubm);
  }
  db.ubm_speech_s = p.ubm_speech_s();
  db.ubm_recordings = p.ubm_recordings();
  db.ubm_trained_unix_s = p.ubm_trained_unix_s();
  for (const auto& q : p.speakers()) {
    EnrolledSpeaker s;
    s.name = q.name();
    if (!db.ubm) throw DatabaseError(w + ": speaker '" + s.name + "' but no background model");
    s.means =
        from_proto(q.means(), static_cast<std::uint32_t>(db.ubm->components()),
                   static_cast<std::uint32_t>(db.ubm->dims()), where, "speaker '" + s.name + "'");
    s.speech_s = q.speech_s();
    s.enrolled_unix_s = q.enrolled_unix_s();
    s.sources.assign(q.sources().begin(), q.sources().end());
    db.speakers.push_back(std::move(s));
  }
  db.validate(where);
  return db;
}

SpeakerDatabase read_database(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw DatabaseError(path.string() +
                        ": cannot open the speaker database: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw DatabaseError(path.string() + ": read error");
  return decode_database(ss.str(), path.string());
}

void write_database(const std::filesystem::path& path, const SpeakerDatabase& db) {
  const std::string bytes = encode_database(db);
  const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string tmpl = (dir / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw DatabaseError(path.string() + ": cannot create a temporary file in " + dir.string() +
                        ": " + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmpl.c_str());
    return DatabaseError(path.string() + ": " + what + ": " + std::strerror(e));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const auto n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) throw fail("chmod failed");
  if (::fsync(fd) != 0) throw fail("fsync failed");
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmpl.c_str());
    throw DatabaseError(path.string() + ": close failed: " + std::strerror(e));
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmpl.c_str());
    throw DatabaseError(path.string() + ": cannot replace it: " + std::strerror(e));
  }
  // The rename itself is durable once the folder is synced.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace sigtrack::speaker

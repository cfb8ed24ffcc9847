#pragma once
// The speaker database file (`--db PATH`): the background model and every enrolled speaker.
//
// Layout (little-endian): 8 bytes "SIGSPKDB", u32 format version, u32 CRC-32 of the payload,
// u64 payload length, then the payload, a protobuf `sigtrack.speaker.db.Database`
// (speaker/models/proto/speaker_db.proto). The version is raised when old readers could
// misread a file; protobuf lets fields be added without that. A file is written to a temporary
// file in the same folder, flushed to disk and renamed over the old one, so a crash leaves the
// old database or the new one, never half of either.
//
// Reading refuses, with a DatabaseError naming the path and what is wrong: a missing file, one
// that is not a speaker database (magic), a newer format version, a truncated or over-long
// file, a CRC mismatch (damage), a payload protobuf cannot parse, and models whose shapes or
// values are impossible (weights not summing to 1, a variance <= 0, a speaker's means of another
// size than the background model's, two speakers of one name).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/speaker/gmm.hpp"

namespace sigtrack::speaker {

inline constexpr std::uint32_t kDatabaseFormatVersion = 1;
inline constexpr std::string_view kDatabaseMagic = "SIGSPKDB";

class DatabaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EnrolledSpeaker {
  std::string name;
  Eigen::MatrixXf means;  // MAP-adapted, M x D
  double speech_s = 0.0;
  std::int64_t enrolled_unix_s = 0;
  std::vector<std::string> sources;
};

struct SpeakerDatabase {
  std::string feature_signature;
  std::optional<DiagonalGmm> ubm;
  double ubm_speech_s = 0.0;
  std::uint32_t ubm_recordings = 0;
  std::int64_t ubm_trained_unix_s = 0;
  std::vector<EnrolledSpeaker> speakers;

  const EnrolledSpeaker* find(std::string_view name) const;
  // Adds, or replaces the speaker of that name; returns true if it replaced one.
  bool put(EnrolledSpeaker speaker);
  bool remove(std::string_view name);
  // Throws DatabaseError (prefixed with `where`) for impossible contents (see the header).
  void validate(std::string_view where) const;
};

// The bytes of a file; `where` names it in errors.
std::string encode_database(const SpeakerDatabase& db);
SpeakerDatabase decode_database(std::string_view bytes, std::string_view where);

SpeakerDatabase read_database(const std::filesystem::path& path);
// Atomic replace (see the header). Throws DatabaseError naming the path on any failure; the old
// file is then untouched.
void write_database(const std::filesystem::path& path, const SpeakerDatabase& db);

}  // namespace sigtrack::speaker

#pragma once
// Event logs: what sig-bag records, what `log:` inputs replay and what `--events-out` writes.
// Two formats, chosen by the file's extension, hold the same records (DESIGN.md, "Record and
// replay" and "Command lines"):
//
// Binary event log (.siglog)
//   offset 0  6 bytes  magic "SIGLOG"
//   offset 6  2 bytes  format version, big-endian: 0x00 0x01 (kSiglogVersion)
//   offset 8  records, in arrival order. Each is a sigtrack.v1.LogRecord in protobuf's
//             length-delimited form (a varint byte count, then the message), as written by
//             google::protobuf::util::SerializeDelimitedToZeroCopyStream.
//   LogRecord.payload holds the event exactly as on the wire; payload_crc32 is its CRC-32
//   (ISO-HDLC, zlib's crc32), because protobuf accepts many damaged
//   payloads as valid messages. The file is a valid log after every flush: whole records only.
//
// JSON lines (.jsonl)
//   One sigtrack.v1.LogEnvelope per line, printed by protobuf's JSON printer with the schema's
//   field names (preserve_proto_field_names) and every primitive field, also zeros
//   (always_print_primitive_fields: an azimuth of 0 deg is "straight ahead", not "missing", so
//   jq/pandas users get the same columns on every line). 64-bit integers are JSON strings, as
//   protobuf's JSON mapping has it ("arrival_time_ns":"1700000000000000000"). The event sits
//   in the oneof field whose number equals its MessageType. Empty lines are skipped; unknown
//   field names are an error (a hand-edited fixture with a typo must not silently lose a
//   field). JSON keeps no unknown fields, so a payload field unknown to this build is dropped
//   on .siglog -> .jsonl.
//
// Damage: a reader returns records up to the first damaged one, then stops and reports where
// (error()); nothing before the damage is lost. Logs hold events only (MessageType >= 16);
// writers refuse anything a reader would stop at, so a writer never "damages" its own file.
// A reader or writer is used from one thread at a time.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/wire/frame.hpp"

namespace sigtrack::eventlog {

inline constexpr std::uint16_t kSiglogVersion = 1;
inline constexpr std::size_t kSiglogHeaderBytes = 8;
inline constexpr std::array<char, kSiglogHeaderBytes> kSiglogHeader{
    'S',
    'I',
    'G',
    'L',
    'O',
    'G',
    static_cast<char>(kSiglogVersion >> 8),
    static_cast<char>(kSiglogVersion & 0xff)};

// Bound on one serialized LogRecord: the largest frame payload plus room for the record's own
// fields. A length prefix claiming more is damage, not a reason to allocate gigabytes.
inline constexpr std::size_t kDefaultMaxRecordBytes = wire::kDefaultMaxPayloadBytes + 64 * 1024;
// A JSON line is several times its binary form (field names, decimal digits, zeros printed).
inline constexpr std::size_t kDefaultMaxJsonLineBytes = 8 * kDefaultMaxRecordBytes;

struct LogOptions {
  std::size_t max_record_bytes = kDefaultMaxRecordBytes;       // .siglog readers and writers
  std::size_t max_json_line_bytes = kDefaultMaxJsonLineBytes;  // .jsonl readers and writers
  // Writers hand their buffer to the OS when it grows past this (always whole records).
  std::size_t write_buffer_bytes = 64 * 1024;
};

// One logged event.
struct EventRecord {
  clock::Nanos arrival_time_ns = 0;  // when the recorder received it (its monotonic clock)
  v1::MessageType type = v1::MESSAGE_TYPE_UNSPECIFIED;
  std::string payload;  // the event serialized as on the wire
  std::string source;   // endpoint it came from (UTF-8), may be empty

  bool operator==(const EventRecord&) const = default;
};

// Where and why a reader stopped.
struct LogError {
  std::string path;
  std::uint64_t byte_offset = 0;   // start of the damaged record (.siglog) or line (.jsonl)
  std::uint64_t line_number = 0;   // 1-based line of the damage (.jsonl); 0 for .siglog
  std::uint64_t record_index = 0;  // 0-based index of the damaged record = good records before it
  std::string what;                // e.g. "payload CRC-32 mismatch (stored ..., computed ...)"

  // "run.siglog: byte 1234, after 6 good records: <what>" or
  // "run.jsonl:12: after 6 good records: <what>".
  std::string message() const;
};

enum class LogFormat { kSiglog, kJsonl };
const char* to_string(LogFormat format);  // "siglog" / "jsonl"

// By extension (".siglog" or ".jsonl", any case); anything else throws std::invalid_argument
// naming the path and both accepted extensions.
LogFormat log_format_for_path(const std::string& path);

class EventLogWriter {
 public:
  virtual ~EventLogWriter() = default;  // closes; errors on this last flush are swallowed
  // Appends a record to the buffer. Throws std::invalid_argument, leaving the log unchanged, for
  // a record no reader would accept: a non-event type (control messages < 16), a payload that
  // does not parse as its type, a source that is not UTF-8, or a record over the size limit.
  // Throws std::runtime_error (naming the path) on an I/O error or after close().
  virtual void write(const EventRecord& record) = 0;
  // Hands everything buffered to the OS: after it the file is a valid log of every record
  // written, and a recorder killed (even by SIGKILL) loses nothing flushed. Not an fsync:
  // a power cut may still lose what the kernel had not written.
  virtual void flush() = 0;
  // Flushes and closes; further writes throw. Idempotent.
  virtual void close() = 0;
  virtual std::uint64_t records_written() const = 0;
  virtual const std::string& path() const = 0;
  virtual LogFormat format() const = 0;
};

class EventLogReader {
 public:
  virtual ~EventLogReader() = default;
  // The next record in file order; std::nullopt at the end or at damage (then error() is set).
  virtual std::optional<EventRecord> next() = 0;
  // Set once reading stopped at damage; empty at a clean end.
  virtual const std::optional<LogError>& error() const = 0;
  virtual std::uint64_t records_read() const = 0;
  virtual const std::string& path() const = 0;
  virtual LogFormat format() const = 0;
};

// Creates or truncates the file; the format comes from the extension. Throws
// std::invalid_argument (extension) or std::runtime_error naming the path (cannot create).
std::unique_ptr<EventLogWriter> open_log_writer(const std::string& path,
                                                const LogOptions& options = {});
// Throws std::invalid_argument (extension) or std::runtime_error naming the path (cannot open).
// A damaged file opens fine: its damage (even a wrong header) is reported through error().
std::unique_ptr<EventLogReader> open_log_reader(const std::string& path,
                                                const LogOptions& options = {});
// The same readers over bytes in memory (tests, fuzzing, logs received whole). `name` stands in
// for the path in errors.
std::unique_ptr<EventLogReader> open_log_reader_from_memory(std::string bytes, LogFormat format,
                                                            std::string name = "<memory>",
                                                            const LogOptions& options = {});

// ---------------------------------------------------------------- records and messages

// A record of an event message; its type by wire::type_of. Throws std::invalid_argument for a
// message that is not an event.
EventRecord make_record(const google::protobuf::Message& event, clock::Nanos arrival_time_ns,
                        std::string source = {});
// write(make_record(event, arrival_time_ns, source)).
void write_event(EventLogWriter& writer, clock::Nanos arrival_time_ns,
                 const google::protobuf::Message& event, std::string source = {});

// The record's event as a message of its type; nullptr for a non-event type or a payload that
// does not parse.
std::unique_ptr<google::protobuf::Message> parse_event(const EventRecord& record);

// EventRecord <-> LogEnvelope: the payload goes into / comes from the oneof field whose number
// equals the type. Both throw std::invalid_argument (non-event type, payload that does not
// parse, envelope without an event).
v1::LogEnvelope to_envelope(const EventRecord& record);
EventRecord from_envelope(const v1::LogEnvelope& envelope);

// CRC-32 of a payload as stored in LogRecord.payload_crc32 (zlib's crc32: the ISO-HDLC CRC,
// check value 0xCBF43926 for "123456789").
std::uint32_t payload_crc32(std::string_view payload);

// One .jsonl line (no trailing newline) and back. Throw std::invalid_argument with the reason.
std::string to_json_line(const EventRecord& record);
EventRecord from_json_line(std::string_view line);

// ---------------------------------------------------------------- offline tools

struct ConvertResult {
  std::uint64_t records = 0;      // records written to the output
  std::optional<LogError> error;  // the input's damage, if reading stopped early
};

// Copies every readable record of in_path to out_path (formats by extension, either way or the
// same), stopping at the input's damage, which the result reports; the output is always a valid
// log. Throws std::invalid_argument if both paths are the same file (it would be truncated) and
// the open_* exceptions.
ConvertResult convert_log(const std::string& in_path, const std::string& out_path,
                          const LogOptions& options = {});

}  // namespace sigtrack::eventlog

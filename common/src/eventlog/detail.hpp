#pragma once
// Internals of the event logs shared by the two formats: files, validation, reader/writer bases.

#include <google/protobuf/io/zero_copy_stream.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sigtrack/eventlog/event_log.hpp"

namespace sigtrack::eventlog::detail {

// "SOUND_EVENT (16)", or "99" for a value the schema does not name.
std::string type_label(int type);

// Why no reader would accept this record (non-event type, payload that does not parse as its
// type, source not UTF-8), or nothing if it is fine. Size limits are the formats' own business.
std::optional<std::string> invalid_reason(const EventRecord& record);

// A file written through a buffer that only ever holds whole records, so every write(2) leaves
// the file a valid log.
class OutputFile {
 public:
  OutputFile(std::string path, std::size_t buffer_bytes);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Append a whole record here, then call record_appended().
  std::string& buffer();
  void record_appended();
  void flush();
  void close();
  const std::string& path() const { return path_; }

 private:
  void write_out();
  void check_usable() const;

  std::string path_;
  std::size_t buffer_bytes_;
  int fd_ = -1;
  bool failed_ = false;
  std::string buffer_;
};

// Bytes to read: a file descriptor or an owned string, as a protobuf ZeroCopyInputStream.
class Input {
 public:
  static std::unique_ptr<Input> open_file(const std::string& path);
  static std::unique_ptr<Input> from_memory(std::string bytes);
  ~Input();
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  google::protobuf::io::ZeroCopyInputStream& stream() { return *stream_; }
  // errno of a failed read (files only), 0 if none.
  int read_errno() const;

 private:
  Input() = default;
  std::string memory_;
  int fd_ = -1;
  std::unique_ptr<google::protobuf::io::ZeroCopyInputStream> stream_;
};

// What every writer shares: the buffered file, the record count, and the check that a record is
// one a reader will accept (readers stop at the first bad record, so one would hide the rest).
class WriterBase : public EventLogWriter {
 public:
  WriterBase(std::string path, LogFormat format, const LogOptions& options)
      : file_(std::move(path), options.write_buffer_bytes), format_(format) {}
  void flush() final { file_.flush(); }
  void close() final { file_.close(); }
  std::uint64_t records_written() const final { return records_; }
  const std::string& path() const final { return file_.path(); }
  LogFormat format() const final { return format_; }

 protected:
  // Throws if the file is closed or failed, or the record is not valid.
  void check_writable(const EventRecord& record) {
    file_.buffer();
    if (auto why = invalid_reason(record))
      throw std::invalid_argument("cannot log to '" + file_.path() + "': " + *why);
  }
  // Call after appending one whole record to file_.buffer().
  void appended() {
    ++records_;
    file_.record_appended();
  }

  OutputFile file_;

 private:
  std::uint64_t records_ = 0;
  LogFormat format_;
};

class ReaderBase : public EventLogReader {
 public:
  ReaderBase(std::unique_ptr<Input> input, std::string path, LogFormat format,
             const LogOptions& options);
  const std::optional<LogError>& error() const final { return error_; }
  std::uint64_t records_read() const final { return records_; }
  const std::string& path() const final { return path_; }
  LogFormat format() const final { return format_; }

 protected:
  // Stops reading with an error; returns nullopt for `return fail(...)`.
  std::optional<EventRecord> fail(std::uint64_t byte_offset, std::uint64_t line_number,
                                  std::string what);
  // Stops reading at a clean end, unless the end was a read error.
  std::optional<EventRecord> end(std::uint64_t byte_offset, std::uint64_t line_number);

  std::unique_ptr<Input> input_;
  LogOptions options_;
  std::uint64_t records_ = 0;
  bool done_ = false;

 private:
  std::string path_;
  LogFormat format_;
  std::optional<LogError> error_;
};

std::unique_ptr<EventLogReader> make_siglog_reader(std::unique_ptr<Input> input, std::string path,
                                                   const LogOptions& options);
std::unique_ptr<EventLogReader> make_jsonl_reader(std::unique_ptr<Input> input, std::string path,
                                                  const LogOptions& options);
std::unique_ptr<EventLogWriter> make_siglog_writer(std::string path, const LogOptions& options);
std::unique_ptr<EventLogWriter> make_jsonl_writer(std::string path, const LogOptions& options);

}  // namespace sigtrack::eventlog::detail

// JSON lines (.jsonl): one LogEnvelope per line (see event_log.hpp).

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>
#include <utility>

#include "detail.hpp"

namespace sigtrack::eventlog::detail {
namespace {

class JsonlWriter final : public WriterBase {
 public:
  JsonlWriter(std::string path, const LogOptions& options)
      : WriterBase(std::move(path), LogFormat::kJsonl, options),
        max_line_bytes_(options.max_json_line_bytes) {}

  void write(const EventRecord& record) override {
    check_writable(record);
    const std::string line = to_json_line(record);
    if (line.size() > max_line_bytes_)
      throw std::invalid_argument(
          fmt::format("cannot log to '{}': the JSON line is {} bytes, over the limit of {} bytes",
                      file_.path(), line.size(), max_line_bytes_));
    std::string& buffer = file_.buffer();
    buffer += line;
    buffer += '\n';
    appended();
  }

 private:
  std::size_t max_line_bytes_;
};

class JsonlReader final : public ReaderBase {
 public:
  JsonlReader(std::unique_ptr<Input> input, std::string path, const LogOptions& options)
      : ReaderBase(std::move(input), std::move(path), LogFormat::kJsonl, options) {}

  std::optional<EventRecord> next() override {
    std::string line;
    while (!done_) {
      const std::uint64_t line_start = offset_;
      const LineStatus status = next_line(line);
      if (status == LineStatus::kEnd) return end(offset_, line_number_ + 1);
      ++line_number_;
      if (status == LineStatus::kTooLong)
        return fail(
            line_start, line_number_,
            fmt::format("line longer than the limit of {} bytes", options_.max_json_line_bytes));
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // empty line
      if (line.back() == '\r') line.pop_back();                            // CRLF file
      try {
        EventRecord record = from_json_line(line);
        if (auto why = invalid_reason(record)) return fail(line_start, line_number_, *why);
        ++records_;
        return record;
      } catch (const std::invalid_argument& e) {
        return fail(line_start, line_number_, e.what());
      }
    }
    return std::nullopt;
  }

 private:
  enum class LineStatus { kLine, kEnd, kTooLong };

  // The next line without its '\n'; a last line without one counts too.
  LineStatus next_line(std::string& line) {
    line.clear();
    auto& stream = input_->stream();
    bool any = false;
    const void* data = nullptr;
    int size = 0;
    while (stream.Next(&data, &size)) {
      if (size == 0) continue;
      any = true;
      const char* begin = static_cast<const char*>(data);
      const void* newline = std::memchr(begin, '\n', static_cast<std::size_t>(size));
      const std::size_t take =
          newline != nullptr ? static_cast<std::size_t>(static_cast<const char*>(newline) - begin)
                             : static_cast<std::size_t>(size);
      if (line.size() + take > options_.max_json_line_bytes) return LineStatus::kTooLong;
      line.append(begin, take);
      if (newline != nullptr) {
        stream.BackUp(size - static_cast<int>(take) - 1);
        offset_ += line.size() + 1;
        return LineStatus::kLine;
      }
    }
    offset_ += line.size();
    return any ? LineStatus::kLine : LineStatus::kEnd;
  }

  std::uint64_t offset_ = 0;  // start of the next line
  std::uint64_t line_number_ = 0;
};

}  // namespace

std::unique_ptr<EventLogReader> make_jsonl_reader(std::unique_ptr<Input> input, std::string path,
                                                  const LogOptions& options) {
  return std::make_unique<JsonlReader>(std::move(input), std::move(path), options);
}

std::unique_ptr<EventLogWriter> make_jsonl_writer(std::string path, const LogOptions& options) {
  return std::make_unique<JsonlWriter>(std::move(path), options);
}

}  // namespace sigtrack::eventlog::detail

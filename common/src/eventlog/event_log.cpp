// Formats by extension, opening logs, converting between them.

#include "sigtrack/eventlog/event_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "detail.hpp"

namespace sigtrack::eventlog {
namespace {

bool ends_with_ci(const std::string& text, std::string_view suffix) {
  if (text.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(),
                    text.end() - static_cast<std::ptrdiff_t>(suffix.size()), [](char a, char b) {
                      return std::tolower(static_cast<unsigned char>(a)) ==
                             std::tolower(static_cast<unsigned char>(b));
                    });
}

}  // namespace

std::string LogError::message() const {
  const std::string where = line_number != 0 ? fmt::format("{}:{}", path, line_number)
                                             : fmt::format("{}: byte {}", path, byte_offset);
  return fmt::format("{}, after {} good record{}: {}", where, record_index,
                     record_index == 1 ? "" : "s", what);
}

const char* to_string(LogFormat format) {
  switch (format) {
    case LogFormat::kSiglog:
      return "siglog";
    case LogFormat::kJsonl:
      return "jsonl";
  }
  return "?";
}

LogFormat log_format_for_path(const std::string& path) {
  if (ends_with_ci(path, ".siglog")) return LogFormat::kSiglog;
  if (ends_with_ci(path, ".jsonl")) return LogFormat::kJsonl;
  throw std::invalid_argument("event log '" + path +
                              "': unknown extension; use .siglog (binary event log) or .jsonl "
                              "(JSON lines)");
}

std::unique_ptr<EventLogWriter> open_log_writer(const std::string& path,
                                                const LogOptions& options) {
  switch (log_format_for_path(path)) {
    case LogFormat::kSiglog:
      return detail::make_siglog_writer(path, options);
    case LogFormat::kJsonl:
      return detail::make_jsonl_writer(path, options);
  }
  throw std::logic_error("unreachable");
}

namespace {

std::unique_ptr<EventLogReader> make_reader(std::unique_ptr<detail::Input> input, LogFormat format,
                                            std::string name, const LogOptions& options) {
  switch (format) {
    case LogFormat::kSiglog:
      return detail::make_siglog_reader(std::move(input), std::move(name), options);
    case LogFormat::kJsonl:
      return detail::make_jsonl_reader(std::move(input), std::move(name), options);
  }
  throw std::logic_error("unreachable");
}

}  // namespace

std::unique_ptr<EventLogReader> open_log_reader(const std::string& path,
                                                const LogOptions& options) {
  const LogFormat format = log_format_for_path(path);
  return make_reader(detail::Input::open_file(path), format, path, options);
}

std::unique_ptr<EventLogReader> open_log_reader_from_memory(std::string bytes, LogFormat format,
                                                            std::string name,
                                                            const LogOptions& options) {
  return make_reader(detail::Input::from_memory(std::move(bytes)), format, std::move(name),
                     options);
}

ConvertResult convert_log(const std::string& in_path, const std::string& out_path,
                          const LogOptions& options) {
  std::error_code ec;
  if (std::filesystem::equivalent(in_path, out_path, ec))
    throw std::invalid_argument("cannot convert '" + in_path + "' onto itself");
  auto reader = open_log_reader(in_path, options);
  auto writer = open_log_writer(out_path, options);
  ConvertResult result;
  while (auto record = reader->next()) {
    writer->write(*record);
    ++result.records;
  }
  writer->close();
  result.error = reader->error();
  return result;
}

}  // namespace sigtrack::eventlog

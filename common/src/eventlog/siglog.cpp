// The binary event log (.siglog): header, then length-delimited LogRecords (see event_log.hpp).

#include <fmt/format.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>

#include <algorithm>
#include <climits>
#include <stdexcept>
#include <utility>

#include "detail.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::eventlog::detail {
namespace {

// Bytes as a C string literal, so a wrong header reads plainly in an error message.
std::string escaped(std::string_view bytes) {
  std::string out = "\"";
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f && c != '"' && c != '\\')
      out += c;
    else
      out += fmt::format("\\x{:02x}", u);
  }
  return out + "\"";
}

class SiglogWriter final : public WriterBase {
 public:
  SiglogWriter(std::string path, const LogOptions& options)
      : WriterBase(std::move(path), LogFormat::kSiglog, options),
        max_record_bytes_(options.max_record_bytes) {
    file_.buffer().append(kSiglogHeader.data(), kSiglogHeader.size());
    file_.flush();  // a recorder killed before its first flush still leaves a valid (empty) log
  }

  void write(const EventRecord& record) override {
    check_writable(record);
    v1::LogRecord out;
    out.set_arrival_time_ns(record.arrival_time_ns);
    out.set_type(record.type);
    out.set_payload(record.payload);
    out.set_payload_crc32(payload_crc32(record.payload));
    out.set_source(record.source);
    const std::size_t bytes = out.ByteSizeLong();
    if (bytes > max_record_bytes_)
      throw std::invalid_argument(
          fmt::format("cannot log to '{}': the record is {} bytes, over the limit of {} bytes",
                      file_.path(), bytes, max_record_bytes_));
    std::string& buffer = file_.buffer();
    const std::size_t before = buffer.size();
    bool ok = false;
    {
      google::protobuf::io::StringOutputStream stream(&buffer);
      ok = google::protobuf::util::SerializeDelimitedToZeroCopyStream(out, &stream);
    }
    if (!ok) {
      buffer.resize(before);
      throw std::runtime_error("cannot serialize a record for '" + file_.path() + "'");
    }
    appended();
  }

 private:
  std::size_t max_record_bytes_;
};

class SiglogReader final : public ReaderBase {
 public:
  SiglogReader(std::unique_ptr<Input> input, std::string path, const LogOptions& options)
      : ReaderBase(std::move(input), std::move(path), LogFormat::kSiglog, options) {}

  std::optional<EventRecord> next() override {
    if (done_) return std::nullopt;
    if (offset_ == 0 && !read_header()) return std::nullopt;

    // One CodedInputStream per record: its destructor hands unread bytes back to the stream.
    google::protobuf::io::CodedInputStream in(&input_->stream());
    const void* data = nullptr;
    int size = 0;
    if (!in.GetDirectBufferPointer(&data, &size)) return end(offset_, 0);

    // Protobuf's delimited form, read step by step (util::ParseDelimitedFromCodedStream would
    // do the same steps but could not say which one failed, nor refuse a huge length first).
    std::uint64_t length = 0;
    if (!in.ReadVarint64(&length)) {
      if (in.GetDirectBufferPointer(&data, &size))
        return fail(offset_, 0, "bad record length prefix (not a varint)");
      return truncated("the file ends inside a record's length prefix");
    }
    const std::size_t limit =
        std::min<std::size_t>(options_.max_record_bytes, static_cast<std::size_t>(INT_MAX));
    if (length > limit)
      return fail(offset_, 0,
                  fmt::format("record length prefix claims {} bytes, over the limit of {} bytes",
                              length, limit));
    std::string bytes;
    if (!in.ReadString(&bytes, static_cast<int>(length)))
      return truncated(fmt::format("the file ends inside a record of {} bytes", length));

    v1::LogRecord record;
    if (!record.ParseFromString(bytes))
      return fail(offset_, 0, "record does not parse as sigtrack.v1.LogRecord");
    if (!wire::is_event_type(record.type()))
      return fail(offset_, 0, "record type " + type_label(record.type()) + " is not an event type");
    const std::uint32_t crc = payload_crc32(record.payload());
    if (crc != record.payload_crc32())
      return fail(offset_, 0,
                  fmt::format("payload CRC-32 mismatch (stored {:#010x}, computed {:#010x})",
                              record.payload_crc32(), crc));
    EventRecord out{record.arrival_time_ns(), record.type(), std::move(*record.mutable_payload()),
                    std::move(*record.mutable_source())};
    if (auto why = invalid_reason(out)) return fail(offset_, 0, *why);

    offset_ += static_cast<std::uint64_t>(in.CurrentPosition());
    ++records_;
    return out;
  }

 private:
  bool read_header() {
    std::string got;
    const void* data = nullptr;
    int size = 0;
    auto& stream = input_->stream();
    while (got.size() < kSiglogHeaderBytes && stream.Next(&data, &size)) {
      const auto take =
          std::min<std::size_t>(static_cast<std::size_t>(size), kSiglogHeaderBytes - got.size());
      got.append(static_cast<const char*>(data), take);
      if (take < static_cast<std::size_t>(size)) stream.BackUp(size - static_cast<int>(take));
    }
    const std::string_view expected(kSiglogHeader.data(), kSiglogHeader.size());
    const std::string_view magic = expected.substr(0, 6);
    std::string what;
    if (got == expected) {
      offset_ = kSiglogHeaderBytes;
      return true;
    }
    if (const int err = input_->read_errno(); err != 0) {
      end(0, 0);
      return false;
    }
    if (got.empty()) {
      what = "empty file: expected the siglog header " + escaped(expected);
    } else if (got.size() < kSiglogHeaderBytes && expected.substr(0, got.size()) == got) {
      what = fmt::format("truncated header: {} of {} bytes ({} expected)", got.size(),
                         kSiglogHeaderBytes, escaped(expected));
    } else if (std::string_view(got).substr(0, magic.size()) != magic) {
      what = "not a siglog file: expected the magic " + escaped(magic) + " at byte 0, found " +
             escaped(got);
    } else {
      const unsigned version =
          (static_cast<unsigned char>(got[6]) << 8) | static_cast<unsigned char>(got[7]);
      what = fmt::format("unsupported siglog format version {} (this build reads version {})",
                         version, kSiglogVersion);
    }
    fail(0, 0, std::move(what));
    return false;
  }

  std::optional<EventRecord> truncated(const std::string& what) {
    if (const int err = input_->read_errno(); err != 0) return end(offset_, 0);
    return fail(offset_, 0, "truncated: " + what);
  }

  std::uint64_t offset_ = 0;  // start of the next record
};

}  // namespace

std::unique_ptr<EventLogReader> make_siglog_reader(std::unique_ptr<Input> input, std::string path,
                                                   const LogOptions& options) {
  return std::make_unique<SiglogReader>(std::move(input), std::move(path), options);
}

std::unique_ptr<EventLogWriter> make_siglog_writer(std::string path, const LogOptions& options) {
  return std::make_unique<SiglogWriter>(std::move(path), options);
}

}  // namespace sigtrack::eventlog::detail

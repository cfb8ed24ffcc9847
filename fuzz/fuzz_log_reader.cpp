// libFuzzer target: both event-log readers on arbitrary bytes. Nothing may crash, hang or leak;
// every record a reader returns must parse as its type and must survive the
// record -> JSON line -> record round trip unchanged (but for unknown fields, which JSON drops).

#include <google/protobuf/stubs/logging.h>
#include <google/protobuf/util/message_differencer.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sigtrack/eventlog/event_log.hpp"

namespace {

using namespace sigtrack::eventlog;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_log_reader: %s\n", what);
  std::abort();
}

void check_record(const EventRecord& record) {
  auto message = parse_event(record);
  if (!message) fail("a reader returned a record whose payload does not parse");
  const EventRecord back = from_json_line(to_json_line(record));  // throws = bug: not caught
  if (back.type != record.type || back.arrival_time_ns != record.arrival_time_ns ||
      back.source != record.source)
    fail("JSON round trip changed the record");
  auto again = parse_event(back);
  if (!again) fail("JSON round trip produced an unparsable payload");
  // JSON has no place for fields this build does not know (or that came with the wrong wire
  // type): dropping them is documented, so compare what JSON can hold.
  message->DiscardUnknownFields();
  google::protobuf::util::MessageDifferencer differencer;
  google::protobuf::util::DefaultFieldComparator comparator;
  comparator.set_treat_nan_as_equal(true);  // NaN is a value the JSON printer keeps ("NaN")
  differencer.set_field_comparator(&comparator);
  if (!differencer.Compare(*message, *again)) fail("JSON round trip changed the event");
}

void read_everything(const std::string& bytes, LogFormat format) {
  LogOptions options;
  options.max_record_bytes = 1 << 20;  // keep the fuzzer's inputs and memory small
  options.max_json_line_bytes = 1 << 20;
  auto reader = open_log_reader_from_memory(bytes, format, "fuzz", options);
  std::uint64_t count = 0;
  while (auto record = reader->next()) {
    check_record(*record);
    ++count;
  }
  if (count != reader->records_read()) fail("records_read() disagrees with the records returned");
  if (reader->next()) fail("a stopped reader returned another record");
  if (reader->error()) {
    if (reader->error()->record_index != count) fail("error names the wrong record index");
    (void)reader->error()->message();
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // proto3 parsers log every invalid UTF-8 string; the fuzzer makes millions.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  read_everything(bytes, LogFormat::kSiglog);
  read_everything(bytes, LogFormat::kJsonl);
  // The same bytes behind a valid header, so the fuzzer need not find the magic first.
  read_everything(std::string(kSiglogHeader.data(), kSiglogHeader.size()) + bytes,
                  LogFormat::kSiglog);
  return 0;
}

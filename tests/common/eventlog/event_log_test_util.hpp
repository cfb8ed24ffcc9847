#pragma once
// Shared by the event-log tests: sample events, a scratch directory, file helpers.

#include <gmock/gmock.h>
#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::eventlog::testing {

namespace fs = std::filesystem;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// Sets every field (recursively, two elements per repeated field) to a value that is not the
// default and that stresses its encoding: negative and 64-bit integers (strings in JSON),
// doubles that need 17 digits, non-ASCII and escaped characters. Reflection, so a field added to
// the schema is covered without touching this test.
inline void fill_every_field(Message* message, int seed, int depth = 0) {
  const auto* descriptor = message->GetDescriptor();
  const auto* reflection = message->GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* f = descriptor->field(i);
    const int n = f->number() + 100 * seed;
    const int count = f->is_repeated() ? 2 : 1;
    for (int k = 0; k < count; ++k) {
      const int v = n + k;
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_INT32: {
          const std::int32_t x = -1000 * v - 7;
          f->is_repeated() ? reflection->AddInt32(message, f, x)
                           : reflection->SetInt32(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_INT64: {
          const std::int64_t x = -(std::int64_t{1} << 53) - 3 - v;  // beyond a double's integers
          f->is_repeated() ? reflection->AddInt64(message, f, x)
                           : reflection->SetInt64(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_UINT32: {
          const std::uint32_t x = 4'000'000'000u - static_cast<std::uint32_t>(v);
          f->is_repeated() ? reflection->AddUInt32(message, f, x)
                           : reflection->SetUInt32(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_UINT64: {
          const std::uint64_t x = (std::uint64_t{1} << 63) + static_cast<std::uint64_t>(v);
          f->is_repeated() ? reflection->AddUInt64(message, f, x)
                           : reflection->SetUInt64(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_DOUBLE: {
          const double x = v / 3.0 - 1e-7;
          f->is_repeated() ? reflection->AddDouble(message, f, x)
                           : reflection->SetDouble(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_FLOAT: {
          const float x = static_cast<float>(v) / 7.0f;
          f->is_repeated() ? reflection->AddFloat(message, f, x)
                           : reflection->SetFloat(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_BOOL:
          f->is_repeated() ? reflection->AddBool(message, f, true)
                           : reflection->SetBool(message, f, true);
          break;
        case FieldDescriptor::CPPTYPE_ENUM: {
          const auto* e = f->enum_type();
          const auto* value = e->value(e->value_count() > 1 ? 1 + (v % (e->value_count() - 1)) : 0);
          f->is_repeated() ? reflection->AddEnum(message, f, value)
                           : reflection->SetEnum(message, f, value);
          break;
        }
        case FieldDescriptor::CPPTYPE_STRING: {
          const std::string x =
              f->type() == FieldDescriptor::TYPE_BYTES
                  ? std::string("\x00\xff\x80 bytes", 10) + std::to_string(v)
                  : "s" + std::to_string(v) + " Kopf \xc3\xa4 \xe2\x86\x92 \"q\"\n\t";
          f->is_repeated() ? reflection->AddString(message, f, x)
                           : reflection->SetString(message, f, x);
          break;
        }
        case FieldDescriptor::CPPTYPE_MESSAGE:
          if (depth < 3)
            fill_every_field(f->is_repeated() ? reflection->AddMessage(message, f)
                                              : reflection->MutableMessage(message, f),
                             seed + k + 1, depth + 1);
          break;
      }
    }
  }
}

// One fully populated message of every event type, in registry order.
inline std::vector<std::unique_ptr<Message>> every_event() {
  std::vector<std::unique_ptr<Message>> out;
  int seed = 1;
  for (const v1::MessageType type : wire::all_event_types()) {
    auto message = wire::new_message(type);
    fill_every_field(message.get(), seed++);
    out.push_back(std::move(message));
  }
  return out;
}

// The same event in both records: type equal, payloads parse to equal messages.
inline ::testing::AssertionResult same_event(const EventRecord& a, const EventRecord& b) {
  if (a.type != b.type)
    return ::testing::AssertionFailure() << "types " << a.type << " vs " << b.type;
  auto ma = parse_event(a);
  auto mb = parse_event(b);
  if (!ma || !mb) return ::testing::AssertionFailure() << "payload does not parse";
  std::string diff;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&diff);
  if (!differencer.Compare(*ma, *mb)) return ::testing::AssertionFailure() << diff;
  if (a.arrival_time_ns != b.arrival_time_ns)
    return ::testing::AssertionFailure()
           << "arrival " << a.arrival_time_ns << " vs " << b.arrival_time_ns;
  if (a.source != b.source)
    return ::testing::AssertionFailure() << "source " << a.source << " vs " << b.source;
  return ::testing::AssertionSuccess();
}

inline std::vector<EventRecord> read_all(EventLogReader& reader) {
  std::vector<EventRecord> out;
  while (auto record = reader.next()) out.push_back(std::move(*record));
  return out;
}

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A fresh directory per test, removed afterwards.
class EventLogTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return (tmp_ / name).string(); }

  sigtrack::testing::TempDir tmp_{"eventlog"};
  const fs::path& dir_ = tmp_.path();
};

}  // namespace sigtrack::eventlog::testing

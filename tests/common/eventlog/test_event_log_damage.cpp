// Event logs: damaged files are read up to the damage, with an error saying where.

#include <google/protobuf/io/coded_stream.h>

#include "event_log_test_util.hpp"

namespace sigtrack::eventlog::testing {
namespace {

using ::testing::HasSubstr;

// Three small events of different types.
std::vector<EventRecord> three_records() {
  v1::MotorState motor;
  motor.mutable_header()->set_node("motor");
  motor.set_body_yaw_deg(-12.5);
  v1::SoundEvent sound;
  sound.set_f0_hz(220);
  sound.add_candidates()->set_azimuth_deg(30);
  v1::MotorCommand command;
  command.set_target_yaw_deg(45);
  command.set_reason("sound-only stream");
  return {make_record(motor, 100, "a"), make_record(sound, 200, "b"),
          make_record(command, 300, "c")};
}

// The record's size in the file, from protobuf's own size functions (not from our reader):
// varint length prefix + serialized LogRecord.
std::size_t framed_size(const EventRecord& r) {
  v1::LogRecord record;
  record.set_arrival_time_ns(r.arrival_time_ns);
  record.set_type(r.type);
  record.set_payload(r.payload);
  record.set_payload_crc32(payload_crc32(r.payload));
  record.set_source(r.source);
  const auto bytes = static_cast<std::uint32_t>(record.ByteSizeLong());
  return google::protobuf::io::CodedOutputStream::VarintSize32(bytes) + bytes;
}

// A raw record (length prefix + LogRecord) as a writer that does not check anything would write.
std::string raw_record(const v1::LogRecord& record) {
  const std::string body = record.SerializeAsString();
  std::string out;
  {
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.WriteVarint32(static_cast<std::uint32_t>(body.size()));
    coded.WriteString(body);
  }
  return out;
}

std::string siglog_of(const std::vector<EventRecord>& records, const std::string& path) {
  auto writer = open_log_writer(path);
  for (const auto& r : records) writer->write(r);
  writer->close();
  return read_file(path);
}

TEST_F(EventLogTest, SiglogTruncatedAtEveryByteKeepsTheCompleteRecords) {
  const auto records = three_records();
  const std::string bytes = siglog_of(records, path("full.siglog"));
  std::vector<std::size_t> boundaries{8};  // after the header, then after each record
  for (const auto& r : records) boundaries.push_back(boundaries.back() + framed_size(r));
  ASSERT_EQ(boundaries.back(), bytes.size());

  for (std::size_t cut = 0; cut <= bytes.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    write_file(path("cut.siglog"), bytes.substr(0, cut));
    auto reader = open_log_reader(path("cut.siglog"));
    const auto back = read_all(*reader);
    std::size_t complete = 0;  // records wholly before the cut
    while (complete < records.size() && boundaries[complete + 1] <= cut) ++complete;
    ASSERT_EQ(back.size(), complete);
    for (std::size_t i = 0; i < complete; ++i) EXPECT_EQ(back[i], records[i]);
    const bool at_boundary =
        std::find(boundaries.begin(), boundaries.end(), cut) != boundaries.end();
    if (at_boundary) {
      EXPECT_FALSE(reader->error()) << reader->error()->message();
      continue;
    }
    ASSERT_TRUE(reader->error());
    const LogError& error = *reader->error();
    EXPECT_EQ(error.record_index, complete);
    EXPECT_EQ(error.byte_offset, cut < 8 ? 0 : boundaries[complete]);
    EXPECT_EQ(error.path, path("cut.siglog"));
    EXPECT_EQ(error.line_number, 0u);
    if (cut == 0)
      EXPECT_THAT(error.what, HasSubstr("empty"));
    else
      EXPECT_THAT(error.what, HasSubstr("truncated"));
    EXPECT_THAT(error.message(), HasSubstr(path("cut.siglog")));
    EXPECT_FALSE(reader->next());  // stays stopped
  }
}

TEST_F(EventLogTest, JsonlTruncatedAtEveryByteKeepsTheCompleteLines) {
  const auto records = three_records();
  auto writer = open_log_writer(path("full.jsonl"));
  for (const auto& r : records) writer->write(r);
  writer->close();
  const std::string text = read_file(path("full.jsonl"));
  std::vector<std::size_t> line_ends;  // index of each '\n'
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_ends.push_back(i);
  ASSERT_EQ(line_ends.size(), 3u);

  for (std::size_t cut = 0; cut <= text.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    auto reader = open_log_reader_from_memory(text.substr(0, cut), LogFormat::kJsonl, "cut.jsonl");
    const auto back = read_all(*reader);
    // A line whose closing brace is before the cut is complete, even without its newline.
    std::size_t complete = 0;
    while (complete < 3 && line_ends[complete] <= cut) ++complete;
    ASSERT_EQ(back.size(), complete);
    for (std::size_t i = 0; i < complete; ++i) EXPECT_TRUE(same_event(back[i], records[i]));
    const std::size_t line_start = complete == 0 ? 0 : line_ends[complete - 1] + 1;
    // Clean: the cut is at a line's start, or just before a newline (the whole line was there).
    bool clean = cut == line_start;
    for (const std::size_t end : line_ends) clean = clean || cut == end;
    if (clean) {
      EXPECT_FALSE(reader->error()) << reader->error()->message();
      continue;
    }
    ASSERT_TRUE(reader->error());
    EXPECT_EQ(reader->error()->line_number, complete + 1);
    EXPECT_EQ(reader->error()->record_index, complete);
    EXPECT_EQ(reader->error()->byte_offset, line_start);
  }
}

TEST_F(EventLogTest, FlippedPayloadByteIsCaughtByTheCrc) {
  const auto records = three_records();
  std::string bytes = siglog_of(records, path("a.siglog"));
  // The second record's payload as it sits in the file (a bytes field is stored verbatim).
  const std::size_t at = bytes.find(records[1].payload);
  ASSERT_NE(at, std::string::npos);
  ASSERT_GE(records[1].payload.size(), 4u);
  bytes[at + records[1].payload.size() / 2] ^= 0x01;
  write_file(path("flip.siglog"), bytes);

  auto reader = open_log_reader(path("flip.siglog"));
  const auto back = read_all(*reader);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0], records[0]);
  ASSERT_TRUE(reader->error());
  EXPECT_THAT(reader->error()->what, HasSubstr("CRC"));
  EXPECT_EQ(reader->error()->record_index, 1u);
  EXPECT_EQ(reader->error()->byte_offset, 8 + framed_size(records[0]));
}

TEST_F(EventLogTest, WrongHeaderIsAnErrorAtOffsetZeroNamingTheExpected) {
  const std::string body = siglog_of(three_records(), path("a.siglog")).substr(8);
  struct Case {
    std::string header;
    std::string expect;
  };
  const std::vector<Case> cases{
      {std::string("SIGLOX\x00\x01", 8), "SIGLOG"},
      {std::string("SIGT\x01\x00\x00\x10", 8), "SIGLOG"},  // a frame, not a log
      {std::string("SIGLOG\x00\x02", 8), "version 2"},
      {"{\"arrival_time_ns\"", "SIGLOG"},  // JSON lines with the wrong extension
  };
  for (const auto& c : cases) {
    auto reader = open_log_reader_from_memory(c.header + body, LogFormat::kSiglog, "bad.siglog");
    EXPECT_FALSE(reader->next());
    ASSERT_TRUE(reader->error());
    EXPECT_EQ(reader->error()->byte_offset, 0u);
    EXPECT_EQ(reader->error()->record_index, 0u);
    EXPECT_THAT(reader->error()->what, HasSubstr(c.expect));
  }
  auto short_header = open_log_reader_from_memory("SIG", LogFormat::kSiglog);
  EXPECT_FALSE(short_header->next());
  ASSERT_TRUE(short_header->error());
  EXPECT_THAT(short_header->error()->what, HasSubstr("truncated header"));
}

TEST_F(EventLogTest, OversizeLengthPrefixIsRefusedBeforeReading) {
  const auto records = three_records();
  std::string bytes = siglog_of({records[0]}, path("a.siglog"));
  const std::size_t damage_at = bytes.size();
  // A length prefix claiming 3 GiB, then a little data.
  std::string prefix;
  {
    google::protobuf::io::StringOutputStream stream(&prefix);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.WriteVarint64(std::uint64_t{3} << 30);
  }
  bytes += prefix + "abcdef";
  auto reader = open_log_reader_from_memory(bytes, LogFormat::kSiglog, "big.siglog");
  const auto back = read_all(*reader);
  ASSERT_EQ(back.size(), 1u);
  ASSERT_TRUE(reader->error());
  EXPECT_EQ(reader->error()->byte_offset, damage_at);
  EXPECT_THAT(reader->error()->what, HasSubstr(std::to_string(std::uint64_t{3} << 30)));
  EXPECT_THAT(reader->error()->what, HasSubstr("limit"));

  // Not a varint at all: eleven continuation bytes.
  auto garbage = open_log_reader_from_memory(
      std::string("SIGLOG\x00\x01", 8) + std::string(11, '\xff') + "tail", LogFormat::kSiglog);
  EXPECT_FALSE(garbage->next());
  ASSERT_TRUE(garbage->error());
  EXPECT_EQ(garbage->error()->byte_offset, 8u);
}

TEST_F(EventLogTest, RecordsThatParseButAreNotEventsStopTheReader) {
  const auto records = three_records();
  const std::string good = siglog_of({records[0]}, path("a.siglog"));
  v1::Hello hello;
  hello.set_node("x");
  v1::LogRecord control;  // a control message, CRC right
  control.set_type(v1::HELLO);
  control.set_payload(hello.SerializeAsString());
  control.set_payload_crc32(payload_crc32(control.payload()));
  v1::LogRecord unknown = control;  // a type this build does not know
  unknown.set_type(static_cast<v1::MessageType>(99));
  v1::LogRecord unparsable;  // CRC right, but the payload is no MotorState
  unparsable.set_type(v1::MOTOR_STATE);
  unparsable.set_payload("\xff\xff\xff\xff");
  unparsable.set_payload_crc32(payload_crc32(unparsable.payload()));
  const std::string not_a_record = std::string("\x03\xff\xff\xff", 4);  // length 3, bad tag

  struct Case {
    std::string bytes;
    std::string expect;
  };
  const std::vector<Case> cases{
      {raw_record(control), "HELLO"},
      {raw_record(unknown), "99"},
      {raw_record(unparsable), "does not parse as sigtrack.v1.MotorState"},
      {not_a_record, "does not parse as sigtrack.v1.LogRecord"}};
  for (const auto& c : cases) {
    // The damage, then a good record that must not be returned (nothing after damage is trusted).
    auto reader = open_log_reader_from_memory(good + c.bytes + good.substr(8), LogFormat::kSiglog,
                                              "x.siglog");
    const auto back = read_all(*reader);
    ASSERT_EQ(back.size(), 1u) << c.expect;
    EXPECT_EQ(back[0], records[0]);
    ASSERT_TRUE(reader->error());
    EXPECT_THAT(reader->error()->what, HasSubstr(c.expect));
    EXPECT_EQ(reader->error()->byte_offset, good.size());
    EXPECT_EQ(reader->error()->record_index, 1u);
  }
}

TEST_F(EventLogTest, CorruptJsonLineStopsThereWithItsLineNumber) {
  const auto records = three_records();
  std::vector<EventRecord> five{records[0], records[1], records[2], records[0], records[1]};
  auto writer = open_log_writer(path("a.jsonl"));
  for (const auto& r : five) writer->write(r);
  writer->close();
  std::string text = read_file(path("a.jsonl"));
  // Break line 3 (mid-line: drop one closing brace).
  std::size_t line3 = 0;
  for (int i = 0; i < 2; ++i) line3 = text.find('\n', line3) + 1;
  const std::size_t end3 = text.find('\n', line3);
  text.erase(end3 - 1, 1);
  write_file(path("bad.jsonl"), text);

  auto reader = open_log_reader(path("bad.jsonl"));
  const auto back = read_all(*reader);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(same_event(back[0], five[0]));
  EXPECT_TRUE(same_event(back[1], five[1]));
  ASSERT_TRUE(reader->error());
  EXPECT_EQ(reader->error()->line_number, 3u);
  EXPECT_EQ(reader->error()->record_index, 2u);
  EXPECT_EQ(reader->error()->byte_offset, line3);
  EXPECT_THAT(reader->error()->message(), HasSubstr(path("bad.jsonl") + ":3"));
}

TEST_F(EventLogTest, JsonLineOverTheLimitIsAnError) {
  LogOptions options;
  options.max_json_line_bytes = 64;
  auto reader = open_log_reader_from_memory(
      "{\"motor_state\": {}}\n{\"motor_state\": {\"error\": \"" + std::string(100, 'x') + "\"}}\n",
      LogFormat::kJsonl, "long.jsonl", options);
  EXPECT_EQ(read_all(*reader).size(), 1u);
  ASSERT_TRUE(reader->error());
  EXPECT_EQ(reader->error()->line_number, 2u);
  EXPECT_THAT(reader->error()->what, HasSubstr("64"));
}

TEST_F(EventLogTest, ConvertingADamagedLogKeepsTheGoodPrefixAndReportsTheDamage) {
  const auto records = three_records();
  const std::string bytes = siglog_of(records, path("a.siglog"));
  write_file(path("cut.siglog"), bytes.substr(0, bytes.size() - 3));
  const auto result = convert_log(path("cut.siglog"), path("out.jsonl"));
  EXPECT_EQ(result.records, 2u);
  ASSERT_TRUE(result.error);
  EXPECT_EQ(result.error->record_index, 2u);
  EXPECT_THAT(result.error->message(), HasSubstr("cut.siglog"));
  auto reader = open_log_reader(path("out.jsonl"));
  const auto back = read_all(*reader);
  EXPECT_FALSE(reader->error());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(same_event(back[1], records[1]));
}

TEST(LogErrorMessage, SaysWhereAndHowManyRecordsAreGood) {
  const LogError bin{"run.siglog", 1234, 0, 6, "payload CRC-32 mismatch"};
  EXPECT_EQ(bin.message(), "run.siglog: byte 1234, after 6 good records: payload CRC-32 mismatch");
  const LogError json{"run.jsonl", 999, 12, 1, "bad"};
  EXPECT_EQ(json.message(), "run.jsonl:12, after 1 good record: bad");
}

}  // namespace
}  // namespace sigtrack::eventlog::testing

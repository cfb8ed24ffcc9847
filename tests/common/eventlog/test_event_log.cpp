// Event logs: formats, round trips of every event type, JSON names, writers, flush, convert.

#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <sstream>

#include "event_log_test_util.hpp"

namespace sigtrack::eventlog::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Records of every event type with distinct arrival times and sources.
std::vector<EventRecord> every_event_record() {
  std::vector<EventRecord> out;
  clock::Nanos arrival = 1'700'000'000'000'000'000LL;  // 64-bit value, a string in JSON
  for (const auto& event : every_event()) {
    out.push_back(make_record(*event, arrival,
                              "tcp://10.0.0." + std::to_string(out.size()) + ":7001 \xc3\xa4"));
    arrival += 40 * clock::kNanosPerMilli;
  }
  return out;
}

void write_all(const std::string& path, const std::vector<EventRecord>& records) {
  auto writer = open_log_writer(path);
  for (const auto& r : records) writer->write(r);
  writer->close();
  EXPECT_EQ(writer->records_written(), records.size());
}

TEST(LogFormat, ByExtension) {
  EXPECT_EQ(log_format_for_path("run.siglog"), LogFormat::kSiglog);
  EXPECT_EQ(log_format_for_path("/a/b.c/run.jsonl"), LogFormat::kJsonl);
  EXPECT_EQ(log_format_for_path("RUN.SIGLOG"), LogFormat::kSiglog);
}

TEST(LogFormat, UnknownExtensionNamesPathAndBothExtensions) {
  for (const std::string bad : {"run.json", "run.siglog.gz", "siglog", "run"}) {
    try {
      log_format_for_path(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("'" + bad + "'"));
      EXPECT_THAT(e.what(), HasSubstr(".siglog"));
      EXPECT_THAT(e.what(), HasSubstr(".jsonl"));
    }
  }
  EXPECT_THROW(open_log_writer("/tmp/x.txt"), std::invalid_argument);
  EXPECT_THROW(open_log_reader("/tmp/x.txt"), std::invalid_argument);
}

TEST(PayloadCrc, IsTheStandardCrc32) {
  // The published check value of CRC-32 (ISO-HDLC, as zlib and PNG use).
  EXPECT_EQ(payload_crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(payload_crc32(""), 0u);
}

TEST_F(EventLogTest, SiglogStartsWithDocumentedHeader) {
  write_all(path("a.siglog"), {});
  // Written out from the layout in event_log.hpp.
  EXPECT_EQ(read_file(path("a.siglog")), std::string("SIGLOG\x00\x01", 8));
  auto reader = open_log_reader(path("a.siglog"));
  EXPECT_FALSE(reader->next());
  EXPECT_FALSE(reader->error());
}

TEST_F(EventLogTest, SiglogRoundTripOfEveryEventType) {
  const auto records = every_event_record();
  ASSERT_EQ(records.size(), 8u);  // every event type of the schema
  write_all(path("all.siglog"), records);
  auto reader = open_log_reader(path("all.siglog"));
  const auto back = read_all(*reader);
  EXPECT_FALSE(reader->error()) << reader->error()->message();
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i], records[i]) << "record " << i;  // the binary log keeps the wire bytes
    EXPECT_TRUE(same_event(back[i], records[i]));
  }
  EXPECT_EQ(reader->records_read(), records.size());
  EXPECT_EQ(reader->format(), LogFormat::kSiglog);
}

TEST_F(EventLogTest, SiglogIsProtobufsDelimitedFormatAfterTheHeader) {
  const auto records = every_event_record();
  write_all(path("all.siglog"), records);
  const std::string bytes = read_file(path("all.siglog"));
  google::protobuf::io::ArrayInputStream in(bytes.data() + 8, static_cast<int>(bytes.size() - 8));
  for (const auto& r : records) {
    v1::LogRecord record;
    bool clean_eof = false;
    ASSERT_TRUE(google::protobuf::util::ParseDelimitedFromZeroCopyStream(&record, &in, &clean_eof));
    EXPECT_EQ(record.arrival_time_ns(), r.arrival_time_ns);
    EXPECT_EQ(record.type(), r.type);
    EXPECT_EQ(record.payload(), r.payload);
    EXPECT_EQ(record.source(), r.source);
    EXPECT_EQ(record.payload_crc32(), payload_crc32(r.payload));
  }
  v1::LogRecord extra;
  bool clean_eof = false;
  EXPECT_FALSE(google::protobuf::util::ParseDelimitedFromZeroCopyStream(&extra, &in, &clean_eof));
  EXPECT_TRUE(clean_eof);
}

TEST_F(EventLogTest, JsonlRoundTripOfEveryEventType) {
  const auto records = every_event_record();
  write_all(path("all.jsonl"), records);
  auto reader = open_log_reader(path("all.jsonl"));
  const auto back = read_all(*reader);
  EXPECT_FALSE(reader->error()) << reader->error()->message();
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_TRUE(same_event(back[i], records[i])) << i;
  // One event per line.
  const std::string text = read_file(path("all.jsonl"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), records.size());
}

TEST_F(EventLogTest, SiglogToJsonlToSiglogKeepsEveryEvent) {
  const auto records = every_event_record();
  write_all(path("a.siglog"), records);
  const auto to_json = convert_log(path("a.siglog"), path("b.jsonl"));
  EXPECT_EQ(to_json.records, records.size());
  EXPECT_FALSE(to_json.error);
  const auto to_bin = convert_log(path("b.jsonl"), path("c.siglog"));
  EXPECT_EQ(to_bin.records, records.size());
  EXPECT_FALSE(to_bin.error);
  auto reader = open_log_reader(path("c.siglog"));
  const auto back = read_all(*reader);
  EXPECT_FALSE(reader->error());
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t i = 0; i < back.size(); ++i) EXPECT_TRUE(same_event(back[i], records[i])) << i;
}

TEST_F(EventLogTest, MemoryReaderReadsWhatTheFileReaderReads) {
  const auto records = every_event_record();
  for (const std::string name : {"m.siglog", "m.jsonl"}) {
    write_all(path(name), records);
    auto reader = open_log_reader_from_memory(read_file(path(name)), log_format_for_path(name));
    const auto back = read_all(*reader);
    EXPECT_FALSE(reader->error());
    ASSERT_EQ(back.size(), records.size()) << name;
    for (std::size_t i = 0; i < back.size(); ++i) EXPECT_TRUE(same_event(back[i], records[i]));
  }
}

TEST_F(EventLogTest, JsonUsesTheSchemasFieldNames) {
  v1::SoundEvent sound;
  sound.mutable_header()->set_node("sound");
  sound.mutable_header()->set_capture_time_ns(123);
  sound.set_f0_hz(210.5);
  auto* c = sound.add_candidates();
  c->set_azimuth_deg(0.0);  // straight ahead: must still be printed
  c->set_belief(0.75);
  write_all(path("s.jsonl"), {make_record(sound, 5, "tcp://sound:7001")});
  const std::string line = read_file(path("s.jsonl"));
  for (const char* name : {"\"arrival_time_ns\"", "\"source\"", "\"sound_event\"", "\"f0_hz\"",
                           "\"azimuth_deg\"", "\"capture_time_ns\"", "\"motor_noise\""})
    EXPECT_THAT(line, HasSubstr(name));
  for (const char* camel : {"f0Hz", "azimuthDeg", "arrivalTimeNs", "soundEvent"})
    EXPECT_THAT(line, Not(HasSubstr(camel)));
  EXPECT_THAT(line, HasSubstr("\"f0_hz\":210.5"));
  EXPECT_THAT(line, HasSubstr("\"azimuth_deg\":0"));
  EXPECT_THAT(line, HasSubstr("\"motor_noise\":false"));
  EXPECT_EQ(line.find('\n'), line.size() - 1);  // exactly one line
}

TEST_F(EventLogTest, ReadsAHandWrittenJsonLine) {
  // Written by hand from the schema: what a user writes for a regression fixture.
  write_file(path("h.jsonl"),
             "\n"
             "{\"arrival_time_ns\": \"2000000\", \"source\": \"tcp://sound:7001\",\r\n"
             "  \"sound_event\": {\"f0_hz\": 200.5}}\n");  // split: JSON lines are one line
  auto bad = open_log_reader(path("h.jsonl"));
  EXPECT_TRUE(read_all(*bad).empty());
  ASSERT_TRUE(bad->error());
  EXPECT_EQ(bad->error()->line_number, 2u);

  write_file(path("h.jsonl"),
             "\n"
             "{\"arrival_time_ns\": \"2000000\", \"source\": \"tcp://sound:7001\", "
             "\"sound_event\": {\"f0_hz\": 200.5, \"candidates\": [{\"azimuth_deg\": -30, "
             "\"belief\": 0.9}], \"header\": {\"node\": \"sound\", \"sequence\": \"7\"}}}\r\n"
             "   \n"
             "{\"arrival_time_ns\": 3000000, \"motor_state\": {\"body_yaw_deg\": 12.5, "
             "\"mode\": \"MOTOR_TRACKING\"}}");  // no final newline
  auto reader = open_log_reader(path("h.jsonl"));
  const auto records = read_all(*reader);
  EXPECT_FALSE(reader->error()) << reader->error()->message();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].arrival_time_ns, 2'000'000);
  EXPECT_EQ(records[0].source, "tcp://sound:7001");
  ASSERT_EQ(records[0].type, v1::SOUND_EVENT);
  v1::SoundEvent sound;
  ASSERT_TRUE(sound.ParseFromString(records[0].payload));
  EXPECT_EQ(sound.f0_hz(), 200.5);
  ASSERT_EQ(sound.candidates_size(), 1);
  EXPECT_EQ(sound.candidates(0).azimuth_deg(), -30.0);
  EXPECT_EQ(sound.candidates(0).belief(), 0.9);
  EXPECT_EQ(sound.header().node(), "sound");
  EXPECT_EQ(sound.header().sequence(), 7u);
  ASSERT_EQ(records[1].type, v1::MOTOR_STATE);
  EXPECT_EQ(records[1].arrival_time_ns, 3'000'000);
  v1::MotorState motor;
  ASSERT_TRUE(motor.ParseFromString(records[1].payload));
  EXPECT_EQ(motor.body_yaw_deg(), 12.5);
  EXPECT_EQ(motor.mode(), v1::MOTOR_TRACKING);
}

TEST(JsonLine, RefusesLinesThatAreNotOneEvent) {
  EXPECT_THROW(from_json_line("{\"arrival_time_ns\": \"1\"}"), std::invalid_argument);  // no event
  EXPECT_THROW(from_json_line("{\"sound_event\": {\"f0_hz\": 1}, \"face_frame\": {}}"),
               std::invalid_argument);  // two events in the oneof
  EXPECT_THROW(from_json_line("{\"sound_event\": {\"f0Hz_typo\": 1}}"), std::invalid_argument);
  EXPECT_THROW(from_json_line("{\"sound_event\": {\"f0_hz\": \"loud\"}}"), std::invalid_argument);
  EXPECT_THROW(from_json_line("[1, 2]"), std::invalid_argument);
  EXPECT_EQ(from_json_line("{\"face_frame\": {}}").type, v1::FACE_FRAME);
}

TEST(Envelope, PutsTheEventInTheOneofFieldNumberedAsItsType) {
  for (const auto& event : every_event()) {
    const EventRecord record = make_record(*event, 9, "src");
    const v1::LogEnvelope envelope = to_envelope(record);
    const auto* field = envelope.GetReflection()->GetOneofFieldDescriptor(
        envelope, v1::LogEnvelope::descriptor()->FindOneofByName("event"));
    ASSERT_NE(field, nullptr);
    EXPECT_EQ(field->number(), static_cast<int>(record.type));
    EXPECT_EQ(field->message_type(), event->GetDescriptor());
    EXPECT_TRUE(same_event(from_envelope(envelope), record));
  }
}

TEST_F(EventLogTest, WritersRefuseWhatNoReaderWouldAccept) {
  v1::MotorState motor;
  motor.set_body_yaw_deg(10);
  v1::Hello hello;
  hello.set_node("x");
  EXPECT_THROW(make_record(hello, 1), std::invalid_argument);
  for (const std::string name : {"r.siglog", "r.jsonl"}) {
    auto writer = open_log_writer(path(name));
    write_event(*writer, 1, motor);
    try {
      writer->write(EventRecord{2, v1::HELLO, hello.SerializeAsString(), ""});
      ADD_FAILURE() << "control message accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("HELLO"));
      EXPECT_THAT(e.what(), HasSubstr(path(name)));
    }
    EXPECT_THROW(writer->write(EventRecord{3, v1::MESSAGE_TYPE_UNSPECIFIED, "", ""}),
                 std::invalid_argument);
    EXPECT_THROW(writer->write(EventRecord{4, static_cast<v1::MessageType>(99), "", ""}),
                 std::invalid_argument);
    // 0xff is not a valid tag/wire-type start of a MotorState.
    EXPECT_THROW(writer->write(EventRecord{5, v1::MOTOR_STATE, "\xff\xff\xff", ""}),
                 std::invalid_argument);
    EXPECT_THROW(writer->write(EventRecord{6, v1::MOTOR_STATE, "", "bad \xff utf8"}),
                 std::invalid_argument);
    write_event(*writer, 7, motor, "ok");
    writer->close();
    EXPECT_EQ(writer->records_written(), 2u);
    EXPECT_THROW(write_event(*writer, 8, motor), std::runtime_error);  // closed

    auto reader = open_log_reader(path(name));
    const auto records = read_all(*reader);
    EXPECT_FALSE(reader->error()) << reader->error()->message();
    ASSERT_EQ(records.size(), 2u) << name;
    EXPECT_EQ(records[0].arrival_time_ns, 1);
    EXPECT_EQ(records[1].arrival_time_ns, 7);
  }
}

TEST_F(EventLogTest, SiglogWriterRefusesARecordOverTheLimit) {
  LogOptions options;
  options.max_record_bytes = 100;
  auto writer = open_log_writer(path("big.siglog"), options);
  v1::MotorCommand small;
  small.set_reason("short");
  v1::MotorCommand big;
  big.set_reason(std::string(200, 'x'));
  write_event(*writer, 1, small);
  EXPECT_THROW(write_event(*writer, 2, big), std::invalid_argument);
  writer->close();
  auto reader = open_log_reader(path("big.siglog"), options);
  EXPECT_EQ(read_all(*reader).size(), 1u);
  EXPECT_FALSE(reader->error());
}

TEST_F(EventLogTest, FileIsAValidLogAfterEveryFlush) {
  for (const std::string name : {"f.siglog", "f.jsonl"}) {
    auto writer = open_log_writer(path(name));
    const auto records = every_event_record();
    for (std::size_t i = 0; i < records.size(); ++i) {
      writer->write(records[i]);
      writer->flush();
      auto reader = open_log_reader(path(name));  // while the writer is still open
      const auto back = read_all(*reader);
      EXPECT_FALSE(reader->error()) << name << " " << reader->error()->message();
      EXPECT_EQ(back.size(), i + 1) << name;
    }
  }
}

TEST_F(EventLogTest, SigkillLosesOnlyTheUnflushedTail) {
  for (const std::string name : {"k.siglog", "k.jsonl"}) {
    const auto records = every_event_record();
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      auto writer = open_log_writer(path(name));
      writer->write(records[0]);
      writer->write(records[1]);
      writer->flush();
      writer->write(records[2]);  // buffered, never flushed
      ::kill(::getpid(), SIGKILL);
      ::_exit(3);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), SIGKILL);
    auto reader = open_log_reader(path(name));
    const auto back = read_all(*reader);
    EXPECT_FALSE(reader->error()) << reader->error()->message();
    ASSERT_EQ(back.size(), 2u) << name;
    EXPECT_TRUE(same_event(back[1], records[1]));
  }
}

TEST_F(EventLogTest, OpenErrorsNameThePath) {
  try {
    open_log_reader(path("missing.siglog"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path("missing.siglog")));
  }
  try {
    open_log_writer(path("no/such/dir/x.jsonl"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path("no/such/dir/x.jsonl")));
  }
  fs::create_directories(path("dir.siglog"));
  EXPECT_THROW(open_log_reader(path("dir.siglog")), std::runtime_error);
}

TEST_F(EventLogTest, ConvertRefusesToOverwriteItsInput) {
  write_all(path("a.siglog"), every_event_record());
  EXPECT_THROW(convert_log(path("a.siglog"), path("./a.siglog")), std::invalid_argument);
  auto reader = open_log_reader(path("a.siglog"));
  EXPECT_EQ(read_all(*reader).size(), 8u);  // untouched
}

}  // namespace
}  // namespace sigtrack::eventlog::testing

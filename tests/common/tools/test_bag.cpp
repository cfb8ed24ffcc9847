// sig-bag against real processes and real files: record from a live publisher, play back into a
// live subscriber, dump and convert, and read a damaged log up to the damage.
#include <gtest/gtest.h>

#include <fstream>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::testing {

// Waits until the log at `path` holds at least `n` complete records (it is being written).
inline bool wait_for_file_records(const std::filesystem::path& path, std::uint64_t n,
                                  std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(path)) {
      try {
        auto reader = eventlog::open_log_reader(path.string());
        std::uint64_t got = 0;
        while (reader->next()) ++got;
        if (got >= n) return true;
      } catch (const std::exception&) {
        // header not written yet
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace sigtrack::testing

namespace sigtrack {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::field;

class Bag : public ::testing::Test {
 protected:
  testing::TempDir tmp{"bag"};
  const std::filesystem::path& dir = tmp.path();
  std::string ep(std::uint16_t port) const { return "127.0.0.1:" + std::to_string(port); }

  // Records `n` probe events from a live publisher into `log`.
  void record(const std::filesystem::path& log, int n) {
    const auto port = testing::free_port();
    ChildProcess pub("sig-probe",
                     {"publish", "--count", std::to_string(n), "--rate", "5000", "--listen",
                      ep(port), "--name", "sound", "--wait-timeout", "20"},
                     dir, "pub");
    ChildProcess rec("sig-bag",
                     {"record", "--endpoint", ep(port), "--out", log.string(), "--topics", "sound"},
                     dir, "rec");
    ASSERT_EQ(pub.wait(60s), 0) << pub.err();
    // The publisher has written everything out; wait for the recorder to have it on disk.
    ASSERT_TRUE(testing::wait_for_file_records(log, static_cast<std::uint64_t>(n), 20s))
        << rec.err();
    rec.signal(SIGINT);
    ASSERT_EQ(rec.wait(10s), 0) << rec.err();
    EXPECT_EQ(field(rec.out(), "recorded"), std::to_string(n)) << rec.out() << rec.err();
  }
};

TEST_F(Bag, RecordsALivePublisherWithArrivalTimes) {
  const auto log = dir / "run.siglog";
  record(log, 2000);
  auto reader = eventlog::open_log_reader(log.string());
  std::uint64_t n = 0;
  clock::Nanos last_arrival = 0;
  while (auto r = reader->next()) {
    ++n;
    EXPECT_EQ(r->type, v1::SOUND_EVENT);
    EXPECT_GE(r->arrival_time_ns, last_arrival);
    last_arrival = r->arrival_time_ns;
    auto m = eventlog::parse_event(*r);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(wire::header_of(*m)->sequence(), n);  // in order, none lost
    EXPECT_EQ(wire::header_of(*m)->node(), "sound");
  }
  EXPECT_FALSE(reader->error().has_value());
  EXPECT_EQ(n, 2000u);
}

TEST_F(Bag, PlaysALogIntoALiveSubscriber) {
  const auto log = dir / "run.siglog";
  record(log, 500);
  const auto port = testing::free_port();
  ChildProcess play("sig-bag",
                    {"play", log.string(), "--pace", "fast", "--on-bag-port", "--listen", ep(port),
                     "--wait-subscribers", "1"},
                    dir, "play");
  ChildProcess sub("sig-probe",
                   {"subscribe", "--from", ep(port), "--expect-node", "bag", "--count", "500",
                    "--check-order", "--name", "association", "--timeout", "30"},
                   dir, "sub");
  ASSERT_EQ(sub.wait(60s), 0) << sub.out() << sub.err();
  ASSERT_EQ(play.wait(30s), 0) << play.err();
  EXPECT_EQ(field(sub.out(), "received"), "500");
  EXPECT_EQ(field(sub.out(), "gaps"), "0");
  EXPECT_EQ(field(play.out(), "played"), "500");
}

TEST_F(Bag, PlaysEachEventOnItsSendersPortAsThatNode) {
  // What a running system sees on replay: association connects to "sound" where the deployment
  // says, expects the node to be "sound", and gets the recorded events there.
  const auto log = dir / "run.siglog";
  record(log, 300);
  const auto port = testing::free_port();
  const std::string port_override = std::to_string(port);
  ChildProcess play("sig-bag",
                    {"play", log.string(), "--pace", "fast", "--wait-subscribers", "1",
                     "--deployment.nodes.sound.port", port_override},
                    dir, "play");
  ChildProcess sub("sig-probe",
                   {"subscribe", "--from", ep(port), "--expect-node", "sound", "--count", "300",
                    "--check-order", "--name", "association", "--timeout", "30"},
                   dir, "sub");
  ASSERT_EQ(sub.wait(60s), 0) << sub.out() << sub.err() << play.err();
  ASSERT_EQ(play.wait(30s), 0) << play.err();
  EXPECT_EQ(field(sub.out(), "received"), "300");
  EXPECT_NE(play.err().find("replaying 'sound' events on port " + port_override), std::string::npos)
      << play.err();
}

TEST_F(Bag, ConvertsToJsonLinesAndBackWithoutLoss) {
  const auto log = dir / "run.siglog";
  record(log, 100);
  const auto jsonl = dir / "run.jsonl";
  const auto back = dir / "back.siglog";
  ChildProcess to_json("sig-bag", {"convert", log.string(), jsonl.string()}, dir, "c1");
  ASSERT_EQ(to_json.wait(30s), 0) << to_json.err();
  ChildProcess to_bin("sig-bag", {"convert", jsonl.string(), back.string()}, dir, "c2");
  ASSERT_EQ(to_bin.wait(30s), 0) << to_bin.err();
  auto a = eventlog::open_log_reader(log.string());
  auto b = eventlog::open_log_reader(back.string());
  std::uint64_t n = 0;
  while (auto ra = a->next()) {
    auto rb = b->next();
    ASSERT_TRUE(rb.has_value());
    EXPECT_EQ(*ra, *rb);
    ++n;
  }
  EXPECT_FALSE(b->next().has_value());
  EXPECT_EQ(n, 100u);
  // Schema field names in the JSON, one event per line.
  const auto text = testing::read_file(jsonl);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 100);
  EXPECT_NE(text.find("\"f0_hz\""), std::string::npos);
  EXPECT_NE(text.find("\"sound_event\""), std::string::npos);
}

TEST_F(Bag, DumpOfATruncatedLogPrintsEverythingBeforeTheDamage) {
  const auto log = dir / "run.siglog";
  record(log, 50);
  const auto size = std::filesystem::file_size(log);
  std::filesystem::resize_file(log, size - 7);  // cut into the last record
  ChildProcess dump("sig-bag", {"dump", log.string()}, dir, "dump");
  EXPECT_EQ(dump.wait(30s), 1);  // damage is an error...
  const auto out = dump.out();
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 49);  // ...after every good record
  EXPECT_NE(dump.err().find("49 records before it"), std::string::npos) << dump.err();
  EXPECT_NE(dump.err().find(log.string()), std::string::npos) << dump.err();
}

TEST_F(Bag, InfoCountsTopicsAndNodes) {
  const auto log = dir / "run.siglog";
  record(log, 30);
  ChildProcess info("sig-bag", {"info", log.string()}, dir, "info");
  ASSERT_EQ(info.wait(30s), 0) << info.err();
  EXPECT_NE(info.out().find("events: 30"), std::string::npos) << info.out();
  EXPECT_NE(info.out().find("topic.sound: 30"), std::string::npos) << info.out();
  EXPECT_NE(info.out().find("node.sound: 30"), std::string::npos) << info.out();
}

TEST_F(Bag, BadArgumentsAreClearErrors) {
  ChildProcess bad_topic(
      "sig-bag", {"record", "--out", (dir / "x.siglog").string(), "--topics", "sounds"}, dir, "bt");
  EXPECT_EQ(bad_topic.wait(30s), 2);
  EXPECT_NE(bad_topic.err().find("unknown topic 'sounds'"), std::string::npos) << bad_topic.err();
  ChildProcess bad_ext("sig-bag", {"record", "--out", (dir / "x.txt").string()}, dir, "be");
  EXPECT_NE(bad_ext.wait(30s), 0);
  EXPECT_NE(bad_ext.err().find(".siglog"), std::string::npos) << bad_ext.err();
}

}  // namespace
}  // namespace sigtrack

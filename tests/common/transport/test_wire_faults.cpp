// Bad input on the wire: each kind of garbage drops only the connection that sent it, the
// publisher logs the peer's address, and keeps serving its other subscribers.
#include <gtest/gtest.h>

#include <random>

#include "sigtrack/transport/executor.hpp"
#include "sigtrack/transport/publisher.hpp"
#include "sigtrack/transport/subscriber.hpp"
#include "transport_test_util.hpp"

namespace sigtrack::transport {
namespace {

using namespace testing;

struct Fault {
  std::string name;
  bool after_handshake;
  std::function<std::string()> bytes;
  std::string logged;  // what the publisher's log must say
};

std::string header_bytes(std::uint16_t type, std::uint32_t length, std::uint8_t version = 1) {
  wire::FrameHeader h;
  h.type = type;
  h.payload_bytes = length;
  h.version = version;
  const auto a = wire::encode_frame_header(h);
  return std::string(a.begin(), a.end());
}

std::vector<Fault> faults() {
  return {
      {"random bytes", false,
       [] {
         std::mt19937 rng(1);
         std::string s(512, '\0');
         for (auto& c : s) c = static_cast<char>(rng());
         s[0] = 'x';  // not 'S': certainly not our magic
         return s;
       },
       "bad magic"},
      {"random bytes after the handshake", true,
       [] { return std::string("\x01\x02garbage-garbage-garbage", 25); }, "bad magic"},
      {"wrong magic", false, [] { return "SIGX" + header_bytes(1, 0).substr(4); }, "bad magic"},
      {"wrong version", false, [] { return header_bytes(v1::HELLO, 0, 9); },
       "unsupported protocol version"},
      {"length over the maximum", false, [] { return header_bytes(v1::HELLO, 0x7fffffff); },
       "larger than the configured maximum"},
      {"unknown type", true, [] { return header_bytes(999, 0); }, "unknown message type"},
      {"payload that does not parse", false,
       [] { return header_bytes(v1::HELLO, 4) + std::string("\xff\xff\xff\xff", 4); },
       "does not parse"},
      {"payload that does not parse after the handshake", true,
       [] { return header_bytes(v1::TIME_SYNC_REQUEST, 3) + std::string("\x0a\x05z", 3); },
       "does not parse"},
      {"truncated frame then close", true,
       [] { return header_bytes(v1::HEARTBEAT, 100) + std::string(40, 'a'); },
       "in the middle of a frame"},
      {"event sent to a publisher", true,
       [] { return wire::encode_frame(v1::SOUND_EVENT, sound_event(1)); },
       "unexpected SOUND_EVENT"},
  };
}

class WireFaults : public ::testing::TestWithParam<int> {};

TEST_P(WireFaults, DropOnlyTheOffendingConnection) {
  const Fault fault = faults()[static_cast<std::size_t>(GetParam())];
  SCOPED_TRACE(fault.name);
  Executor executor(2);
  executor.start();
  CapturedLog log("pub");
  CapturedLog sub_log("sub");
  auto opts = options_for("sound");
  opts.max_frame_bytes = 1 << 20;
  Publisher pub(executor.context(), opts, "127.0.0.1", 0, clock::SteadyClock::instance(),
                log.logger);
  pub.start();

  Subscriber good(executor.context(), options_for("association"),
                  {"sound", "127.0.0.1", pub.port()}, {v1::SOUND_EVENT},
                  clock::SteadyClock::instance(), sub_log.logger);
  std::atomic<std::uint64_t> last_seq{0};
  good.on_event([&](v1::MessageType, const std::string&, const google::protobuf::Message& m) {
    last_seq = wire::header_of(m)->sequence();
  });
  good.start();
  ASSERT_TRUE(wait_for([&] { return pub.subscriber_count(v1::SOUND_EVENT) == 1; }));

  {
    RawClient bad(pub.port());
    if (fault.after_handshake) {
      ASSERT_TRUE(bad.handshake("viewer", kKey, {v1::SOUND_EVENT}));
    }
    bad.send_bytes(fault.bytes());
    if (fault.name == "truncated frame then close") {
      bad.close();  // we hang up mid-frame; the publisher must notice and log it
    } else {
      EXPECT_TRUE(bad.closed_by_peer()) << "publisher kept a connection that sent " << fault.name;
    }
    const std::string address = "127.0.0.1:" + std::to_string(bad.local_port());
    EXPECT_TRUE(log.eventually_contains("protocol error from peer")) << log.all();
    EXPECT_TRUE(log.contains(address)) << log.all();
    EXPECT_TRUE(log.contains(fault.logged)) << log.all();
  }
  EXPECT_GE(pub.stats().protocol_errors, 1u);

  // The good subscriber is still served, on the same connection.
  for (std::uint64_t i = 1; i <= 50; ++i) pub.publish(sound_event(i));
  EXPECT_TRUE(wait_for([&] { return last_seq.load() == 50; }));
  EXPECT_EQ(good.stats().connects, 1u);
  good.stop();
  pub.stop();
  executor.stop();
}

INSTANTIATE_TEST_SUITE_P(AllFaults, WireFaults,
                         ::testing::Range(0, static_cast<int>(faults().size())),
                         [](const ::testing::TestParamInfo<int>& p) {
                           std::string n = faults()[static_cast<std::size_t>(p.param)].name;
                           for (auto& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace sigtrack::transport

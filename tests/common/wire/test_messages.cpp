#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "sigtrack/wire/frame.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::wire {
namespace {

using google::protobuf::util::MessageDifferencer;

void fill_header(v1::Header* h, std::uint64_t seq) {
  h->set_node("sound");
  h->set_sequence(seq);
  h->set_capture_time_ns(1'700'000'000'123'456'789LL);
  h->set_local_capture_time_ns(-42);
  h->set_time_uncertainty_ms(0.25);
}

// One message of every type with every kind of field set, so a round trip checks them all.
std::vector<std::unique_ptr<google::protobuf::Message>> every_message() {
  std::vector<std::unique_ptr<google::protobuf::Message>> out;
  auto sound = std::make_unique<v1::SoundEvent>();
  fill_header(sound->mutable_header(), 1);
  sound->set_f0_hz(210.5);
  auto* pk = sound->add_peaks();
  pk->set_frequency_hz(421.0);
  pk->set_power_db(-20);
  pk->set_ipd_rad(-0.7);
  pk->set_iid_db(1.5);
  pk->set_harmonic_number(2);
  for (int i = 0; i < 20; ++i) {
    auto* c = sound->add_candidates();
    c->set_azimuth_deg(-90 + 5 * i);
    c->set_belief(1.0 / (i + 1));
  }
  sound->set_motor_noise(true);
  out.push_back(std::move(sound));

  auto face = std::make_unique<v1::FaceFrame>();
  fill_header(face->mutable_header(), 2);
  auto* f = face->add_faces();
  f->mutable_box()->set_x_px(10);
  f->mutable_box()->set_width_px(64);
  f->set_distance_m(1.5);
  f->set_azimuth_deg(12.5);
  f->set_elevation_deg(-3);
  auto* id = f->add_ids();
  id->set_name("Allison");
  id->set_probability(0.9);
  face->set_image_width_px(640);
  out.push_back(std::move(face));

  auto speaker = std::make_unique<v1::SpeakerEvent>();
  fill_header(speaker->mutable_header(), 3);
  auto* s = speaker->add_speakers();
  s->set_name("Carlo");
  s->set_probability(0.7);
  speaker->set_span_start_time_ns(5);
  speaker->set_span_end_time_ns(10);
  out.push_back(std::move(speaker));

  auto stereo = std::make_unique<v1::StereoFrame>();
  fill_header(stereo->mutable_header(), 4);
  auto* o = stereo->add_objects();
  o->set_distance_m(2.0);
  o->set_azimuth_deg(-30);
  o->set_width_m(0.45);
  o->set_disparity_px(33.5);
  out.push_back(std::move(stereo));

  auto motor = std::make_unique<v1::MotorState>();
  fill_header(motor->mutable_header(), 5);
  motor->set_body_yaw_deg(15);
  motor->set_velocity_deg_s(-40);
  motor->set_pwm_duty(-0.3);
  motor->set_mode(v1::MOTOR_TRACKING);
  out.push_back(std::move(motor));

  auto cmd = std::make_unique<v1::MotorCommand>();
  fill_header(cmd->mutable_header(), 6);
  cmd->set_target_yaw_deg(45);
  cmd->set_focus_stream_id(7);
  cmd->set_reason("sound-only stream");
  out.push_back(std::move(cmd));

  auto snap = std::make_unique<v1::StreamSnapshot>();
  fill_header(snap->mutable_header(), 7);
  auto* st = snap->add_streams();
  st->set_id(9);
  st->set_kind(v1::STREAM_ASSOCIATION);
  st->set_azimuth_deg(44);
  st->add_member_ids(3);
  st->add_member_ids(4);
  st->set_state(v1::STREAM_DORMANT);
  snap->set_focus_stream_id(9);
  out.push_back(std::move(snap));

  auto status = std::make_unique<v1::NodeStatus>();
  fill_header(status->mutable_header(), 8);
  status->set_cycle_time_ms(30);
  auto* peer = status->add_peers();
  peer->set_peer("association@127.0.0.1:7001");
  peer->set_dropped(12);
  status->set_clock_offset_ms(-2.5);
  out.push_back(std::move(status));

  auto hello = std::make_unique<v1::Hello>();
  hello->set_node("viewer");
  hello->set_protocol_version(1);
  hello->set_client_nonce(std::string(32, '\x01'));
  hello->add_topics(v1::SOUND_EVENT);
  out.push_back(std::move(hello));

  auto challenge = std::make_unique<v1::AuthChallenge>();
  challenge->set_node("sound");
  challenge->set_server_nonce(std::string(32, '\x02'));
  challenge->set_server_mac(std::string(32, '\x03'));
  out.push_back(std::move(challenge));

  auto response = std::make_unique<v1::AuthResponse>();
  response->set_client_mac(std::string(32, '\x04'));
  out.push_back(std::move(response));

  auto result = std::make_unique<v1::AuthResult>();
  result->set_accepted(false);
  result->set_reason("unknown node");
  out.push_back(std::move(result));

  auto hb = std::make_unique<v1::Heartbeat>();
  hb->set_local_time_ns(99);
  out.push_back(std::move(hb));

  auto req = std::make_unique<v1::TimeSyncRequest>();
  req->set_id(1);
  req->set_t1_ns(100);
  out.push_back(std::move(req));

  auto rep = std::make_unique<v1::TimeSyncReply>();
  rep->set_id(1);
  rep->set_t1_ns(100);
  rep->set_t2_ns(200);
  rep->set_t3_ns(300);
  out.push_back(std::move(rep));
  return out;
}

TEST(Messages, EveryTypeRoundTripsThroughAFrame) {
  const auto messages = every_message();
  // All 15 wire types are covered.
  ASSERT_EQ(messages.size(), 15u);
  std::string stream;
  for (const auto& m : messages) stream += encode_frame(type_of(*m), *m);
  FrameDecoder decoder;
  ASSERT_TRUE(decoder.feed(stream));
  for (const auto& m : messages) {
    auto frame = decoder.next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->type, type_of(*m));
    auto back = new_message(frame->type);
    ASSERT_NE(back, nullptr);
    ASSERT_TRUE(back->ParseFromString(frame->payload));
    EXPECT_TRUE(MessageDifferencer::Equals(*m, *back)) << m->GetTypeName();
  }
  EXPECT_FALSE(decoder.next().has_value());
}

TEST(Messages, TopicNamesRoundTrip) {
  for (auto type : all_event_types()) {
    const auto name = topic_name(type);
    ASSERT_FALSE(name.empty());
    EXPECT_EQ(topic_from_name(name), type);
  }
  EXPECT_EQ(topic_from_name("sound"), v1::SOUND_EVENT);
  EXPECT_EQ(topic_from_name("command"), v1::MOTOR_COMMAND);
  EXPECT_FALSE(topic_from_name("nonsense").has_value());
  EXPECT_EQ(all_event_types().size(), 8u);
}

TEST(Messages, HeaderOfEventsOnly) {
  v1::FaceFrame face;
  face.mutable_header()->set_sequence(77);
  ASSERT_NE(header_of(face), nullptr);
  EXPECT_EQ(header_of(face)->sequence(), 77u);
  mutable_header_of(face)->set_node("face");
  EXPECT_EQ(face.header().node(), "face");
  v1::Heartbeat hb;
  EXPECT_EQ(header_of(hb), nullptr);
}

TEST(Messages, TypeMappingIsConsistent) {
  EXPECT_EQ(message_type_v<v1::StereoFrame>, v1::STEREO_FRAME);
  EXPECT_EQ(type_of(v1::StereoFrame{}), v1::STEREO_FRAME);
  EXPECT_TRUE(is_event_type(v1::NODE_STATUS));
  EXPECT_FALSE(is_event_type(v1::HELLO));
  EXPECT_FALSE(is_known_type(0));
  EXPECT_FALSE(is_known_type(999));
  EXPECT_EQ(new_message(v1::MESSAGE_TYPE_UNSPECIFIED), nullptr);
}

}  // namespace
}  // namespace sigtrack::wire

#include "sigtrack/wire/messages.hpp"

#include <array>
#include <stdexcept>
#include <utility>

namespace sigtrack::wire {
namespace {

struct Entry {
  v1::MessageType type;
  std::string_view topic;  // empty for control messages
  const google::protobuf::Message* prototype;
};

const std::array<Entry, 15>& registry() {
  static const std::array<Entry, 15> entries{{
      {v1::HELLO, "", &v1::Hello::default_instance()},
      {v1::AUTH_CHALLENGE, "", &v1::AuthChallenge::default_instance()},
      {v1::AUTH_RESPONSE, "", &v1::AuthResponse::default_instance()},
      {v1::AUTH_RESULT, "", &v1::AuthResult::default_instance()},
      {v1::HEARTBEAT, "", &v1::Heartbeat::default_instance()},
      {v1::TIME_SYNC_REQUEST, "", &v1::TimeSyncRequest::default_instance()},
      {v1::TIME_SYNC_REPLY, "", &v1::TimeSyncReply::default_instance()},
      {v1::SOUND_EVENT, "sound", &v1::SoundEvent::default_instance()},
      {v1::FACE_FRAME, "face", &v1::FaceFrame::default_instance()},
      {v1::SPEAKER_EVENT, "speaker", &v1::SpeakerEvent::default_instance()},
      {v1::STEREO_FRAME, "stereo", &v1::StereoFrame::default_instance()},
      {v1::MOTOR_STATE, "motor", &v1::MotorState::default_instance()},
      {v1::MOTOR_COMMAND, "command", &v1::MotorCommand::default_instance()},
      {v1::STREAM_SNAPSHOT, "streams", &v1::StreamSnapshot::default_instance()},
      {v1::NODE_STATUS, "status", &v1::NodeStatus::default_instance()},
  }};
  return entries;
}

const Entry* find(int type) {
  for (const auto& e : registry())
    if (e.type == type) return &e;
  return nullptr;
}

}  // namespace

bool is_known_type(int type) { return find(type) != nullptr; }

bool is_event_type(v1::MessageType type) {
  const Entry* e = find(type);
  return e != nullptr && !e->topic.empty();
}

std::unique_ptr<google::protobuf::Message> new_message(v1::MessageType type) {
  const Entry* e = find(type);
  if (e == nullptr) return nullptr;
  return std::unique_ptr<google::protobuf::Message>(e->prototype->New());
}

std::string_view topic_name(v1::MessageType type) {
  const Entry* e = find(type);
  return e == nullptr ? std::string_view{} : e->topic;
}

std::optional<v1::MessageType> topic_from_name(std::string_view name) {
  for (const auto& e : registry())
    if (!e.topic.empty() && e.topic == name) return e.type;
  return std::nullopt;
}

std::vector<v1::MessageType> all_event_types() {
  std::vector<v1::MessageType> out;
  for (const auto& e : registry())
    if (!e.topic.empty()) out.push_back(e.type);
  return out;
}

std::vector<v1::MessageType> topics_from_names(const std::vector<std::string>& names) {
  std::vector<v1::MessageType> out;
  for (const auto& n : names) {
    const auto t = topic_from_name(n);
    if (!t) {
      std::string all;
      for (auto e : all_event_types())
        all += (all.empty() ? "" : ", ") + std::string(topic_name(e));
      throw std::invalid_argument("--topics: unknown topic '" + n + "' (expected: " + all + ")");
    }
    out.push_back(*t);
  }
  return out;
}

v1::MessageType type_of(const google::protobuf::Message& message) {
  for (const auto& e : registry())
    if (e.prototype->GetDescriptor() == message.GetDescriptor()) return e.type;
  return v1::MESSAGE_TYPE_UNSPECIFIED;
}

const v1::Header* header_of(const google::protobuf::Message& message) {
  if (!is_event_type(type_of(message))) return nullptr;
  // Every event declares `Header header = 1`.
  const auto* field = message.GetDescriptor()->FindFieldByNumber(1);
  return &static_cast<const v1::Header&>(message.GetReflection()->GetMessage(message, field));
}

v1::Header* mutable_header_of(google::protobuf::Message& message) {
  if (!is_event_type(type_of(message))) return nullptr;
  const auto* field = message.GetDescriptor()->FindFieldByNumber(1);
  return static_cast<v1::Header*>(message.GetReflection()->MutableMessage(&message, field));
}

}  // namespace sigtrack::wire

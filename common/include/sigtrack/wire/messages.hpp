#pragma once
// The registry of message types: MessageType <-> C++ message class <-> topic name.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::wire {

// True for the types a frame may carry (control and events).
bool is_known_type(int type);
// True for events (what topics carry and logs hold).
bool is_event_type(v1::MessageType type);

// A new, empty message of the type, or nullptr for an unknown type.
std::unique_ptr<google::protobuf::Message> new_message(v1::MessageType type);

// Topic names used in configs and on the command line: "sound", "face", "speaker", "stereo",
// "motor", "command", "streams", "status".
std::string_view topic_name(v1::MessageType type);
std::optional<v1::MessageType> topic_from_name(std::string_view name);
std::vector<v1::MessageType> all_event_types();
// Topic names as given on a command line -> types; an unknown name is std::invalid_argument
// naming it and the accepted names.
std::vector<v1::MessageType> topics_from_names(const std::vector<std::string>& names);

// The MessageType of a message by its descriptor, or MESSAGE_TYPE_UNSPECIFIED.
v1::MessageType type_of(const google::protobuf::Message& message);

// The event's header (events only), or nullptr.
const v1::Header* header_of(const google::protobuf::Message& message);
v1::Header* mutable_header_of(google::protobuf::Message& message);

// Compile-time mapping for the typed API.
template <typename T>
struct MessageTypeOf;
#define SIGTRACK_MESSAGE_TYPE(Cls, Enum)               \
  template <>                                          \
  struct MessageTypeOf<v1::Cls> {                      \
    static constexpr v1::MessageType value = v1::Enum; \
  };
SIGTRACK_MESSAGE_TYPE(Hello, HELLO)
SIGTRACK_MESSAGE_TYPE(AuthChallenge, AUTH_CHALLENGE)
SIGTRACK_MESSAGE_TYPE(AuthResponse, AUTH_RESPONSE)
SIGTRACK_MESSAGE_TYPE(AuthResult, AUTH_RESULT)
SIGTRACK_MESSAGE_TYPE(Heartbeat, HEARTBEAT)
SIGTRACK_MESSAGE_TYPE(TimeSyncRequest, TIME_SYNC_REQUEST)
SIGTRACK_MESSAGE_TYPE(TimeSyncReply, TIME_SYNC_REPLY)
SIGTRACK_MESSAGE_TYPE(SoundEvent, SOUND_EVENT)
SIGTRACK_MESSAGE_TYPE(FaceFrame, FACE_FRAME)
SIGTRACK_MESSAGE_TYPE(SpeakerEvent, SPEAKER_EVENT)
SIGTRACK_MESSAGE_TYPE(StereoFrame, STEREO_FRAME)
SIGTRACK_MESSAGE_TYPE(MotorState, MOTOR_STATE)
SIGTRACK_MESSAGE_TYPE(MotorCommand, MOTOR_COMMAND)
SIGTRACK_MESSAGE_TYPE(StreamSnapshot, STREAM_SNAPSHOT)
SIGTRACK_MESSAGE_TYPE(NodeStatus, NODE_STATUS)
#undef SIGTRACK_MESSAGE_TYPE

template <typename T>
inline constexpr v1::MessageType message_type_v = MessageTypeOf<T>::value;

}  // namespace sigtrack::wire

// EventRecord <-> messages, LogEnvelope and JSON lines; record validation.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/json_util.h>
#include <zlib.h>

#include <climits>
#include <stdexcept>
#include <utility>

#include "detail.hpp"
#include "sigtrack/wire/messages.hpp"

namespace sigtrack::eventlog {
namespace detail {
namespace {

const google::protobuf::OneofDescriptor& event_oneof() {
  static const auto* oneof = v1::LogEnvelope::descriptor()->FindOneofByName("event");
  return *oneof;
}

// The envelope's oneof field for an event type, or nullptr.
const google::protobuf::FieldDescriptor* envelope_field(v1::MessageType type) {
  if (!wire::is_event_type(type)) return nullptr;
  const auto* field = v1::LogEnvelope::descriptor()->FindFieldByNumber(type);
  if (field == nullptr || field->containing_oneof() != &event_oneof()) return nullptr;
  return field;
}

std::string not_an_event(int type) {
  return "type " + type_label(type) + " is not an event type (logs hold events, MessageType 16 " +
         "and up)";
}

// nullptr and *why set when the payload is not an event of its type.
std::unique_ptr<google::protobuf::Message> parse_payload(v1::MessageType type,
                                                         const std::string& payload,
                                                         std::string* why) {
  if (!wire::is_event_type(type)) {
    *why = not_an_event(type);
    return nullptr;
  }
  auto message = wire::new_message(type);
  if (payload.size() > static_cast<std::size_t>(INT_MAX) ||
      !message->ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    *why = "payload does not parse as " + message->GetDescriptor()->full_name();
    return nullptr;
  }
  return message;
}

const google::protobuf::util::JsonPrintOptions& print_options() {
  static const auto options = [] {
    google::protobuf::util::JsonPrintOptions o;
    o.add_whitespace = false;  // one record per line
    o.preserve_proto_field_names = true;
    o.always_print_primitive_fields = true;  // why: see event_log.hpp
    return o;
  }();
  return options;
}

}  // namespace

std::string type_label(int type) {
  const auto* value = v1::MessageType_descriptor()->FindValueByNumber(type);
  if (value == nullptr) return std::to_string(type);
  return value->name() + " (" + std::to_string(type) + ")";
}

std::optional<std::string> invalid_reason(const EventRecord& record) {
  std::string why;
  if (!parse_payload(record.type, record.payload, &why)) return why;
  if (!record.source.empty()) {
    // proto3 refuses to parse a string field that is not UTF-8, so such a source would make the
    // record (and everything after it) unreadable. Let protobuf itself be the judge.
    v1::LogRecord probe;
    probe.set_source(record.source);
    v1::LogRecord back;
    if (!back.ParseFromString(probe.SerializeAsString())) return "source is not valid UTF-8";
  }
  return std::nullopt;
}

}  // namespace detail

std::uint32_t payload_crc32(std::string_view payload) {
  // zlib's crc32 reads several bytes a step where Boost's crc_32_type reads one; crc32_z takes
  // a size_t length.
  return static_cast<std::uint32_t>(crc32_z(
      crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(payload.data()), payload.size()));
}

EventRecord make_record(const google::protobuf::Message& event, clock::Nanos arrival_time_ns,
                        std::string source) {
  const v1::MessageType type = wire::type_of(event);
  if (!wire::is_event_type(type))
    throw std::invalid_argument("cannot log a " + event.GetDescriptor()->full_name() +
                                ": logs hold events only");
  return EventRecord{arrival_time_ns, type, event.SerializeAsString(), std::move(source)};
}

void write_event(EventLogWriter& writer, clock::Nanos arrival_time_ns,
                 const google::protobuf::Message& event, std::string source) {
  writer.write(make_record(event, arrival_time_ns, std::move(source)));
}

std::unique_ptr<google::protobuf::Message> parse_event(const EventRecord& record) {
  std::string why;
  return detail::parse_payload(record.type, record.payload, &why);
}

v1::LogEnvelope to_envelope(const EventRecord& record) {
  const auto* field = detail::envelope_field(record.type);
  if (field == nullptr) throw std::invalid_argument(detail::not_an_event(record.type));
  v1::LogEnvelope envelope;
  envelope.set_arrival_time_ns(record.arrival_time_ns);
  envelope.set_source(record.source);
  auto* event = envelope.GetReflection()->MutableMessage(&envelope, field);
  if (record.payload.size() > static_cast<std::size_t>(INT_MAX) ||
      !event->ParseFromArray(record.payload.data(), static_cast<int>(record.payload.size())))
    throw std::invalid_argument("payload does not parse as " + event->GetDescriptor()->full_name());
  return envelope;
}

EventRecord from_envelope(const v1::LogEnvelope& envelope) {
  const auto* reflection = envelope.GetReflection();
  const auto* field = reflection->GetOneofFieldDescriptor(envelope, &detail::event_oneof());
  if (field == nullptr) throw std::invalid_argument("the envelope holds no event");
  const auto type = static_cast<v1::MessageType>(field->number());
  if (!wire::is_event_type(type)) throw std::invalid_argument(detail::not_an_event(type));
  return EventRecord{envelope.arrival_time_ns(), type,
                     reflection->GetMessage(envelope, field).SerializeAsString(),
                     envelope.source()};
}

std::string to_json_line(const EventRecord& record) {
  const v1::LogEnvelope envelope = to_envelope(record);
  std::string line;
  const auto status =
      google::protobuf::util::MessageToJsonString(envelope, &line, detail::print_options());
  if (!status.ok()) throw std::invalid_argument("cannot print as JSON: " + status.ToString());
  return line;
}

EventRecord from_json_line(std::string_view line) {
  v1::LogEnvelope envelope;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;  // a typo in a hand-edited line must not vanish
  const auto status =
      google::protobuf::util::JsonStringToMessage({line.data(), line.size()}, &envelope, options);
  if (!status.ok())
    throw std::invalid_argument("not a sigtrack.v1.LogEnvelope in JSON: " + status.ToString());
  if (envelope.event_case() == v1::LogEnvelope::EVENT_NOT_SET)
    throw std::invalid_argument("the line holds no event (one of sound_event, face_frame, ...)");
  return from_envelope(envelope);
}

}  // namespace sigtrack::eventlog

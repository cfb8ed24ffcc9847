#pragma once
// Framing of messages on a byte stream (TCP): a fixed 12-byte header, then the payload.
//
//   offset 0  4 bytes  magic "SIGT"
//   offset 4  1 byte   protocol version (kProtocolVersion)
//   offset 5  1 byte   flags (reserved: must be 0 in version 1)
//   offset 6  2 bytes  message type (sigtrack.v1.MessageType), big-endian
//   offset 8  4 bytes  payload length in bytes, big-endian
//
// Big-endian ("network order") so a capture reads naturally in a hex dump.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::wire {

inline constexpr std::array<std::uint8_t, 4> kMagic{'S', 'I', 'G', 'T'};
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kFrameHeaderSize = 12;
// Default bound on a payload; nodes configure their own (transport.max_frame_bytes).
inline constexpr std::uint32_t kDefaultMaxPayloadBytes = 16u * 1024u * 1024u;

struct FrameHeader {
  std::uint16_t type = 0;
  std::uint32_t payload_bytes = 0;
  std::uint8_t version = kProtocolVersion;
  std::uint8_t flags = 0;
};

// The 12 header bytes for a frame.
std::array<std::uint8_t, kFrameHeaderSize> encode_frame_header(const FrameHeader& header);

// A complete frame (header + payload) ready to write.
std::string encode_frame(v1::MessageType type, std::string_view payload);
std::string encode_frame(v1::MessageType type, const google::protobuf::Message& message);

enum class FrameError {
  kNone,
  kBadMagic,
  kBadVersion,
  kBadFlags,
  kTooLarge,
  kUnknownType,
  kBadPayload,  // set by the caller when the payload does not parse
};
const char* to_string(FrameError error);

struct Frame {
  v1::MessageType type = v1::MESSAGE_TYPE_UNSPECIFIED;
  std::string payload;
};

// Incremental decoder: feed bytes as they arrive, take whole frames out. After an error the
// decoder stays failed (the connection must be dropped: framing cannot be resynchronised).
class FrameDecoder {
 public:
  explicit FrameDecoder(std::uint32_t max_payload_bytes = kDefaultMaxPayloadBytes);

  // Appends bytes; returns false if the stream is now in error.
  bool feed(std::span<const std::uint8_t> bytes);
  bool feed(std::string_view bytes);

  // The next complete frame, if any. Check error() when this returns nothing.
  std::optional<Frame> next();

  FrameError error() const { return error_; }
  // Bytes received but not yet returned as frames (a partial frame).
  std::size_t buffered_bytes() const { return buffer_.size() - read_pos_; }

 private:
  bool check_header();

  std::uint32_t max_payload_bytes_;
  std::vector<std::uint8_t> buffer_;
  std::size_t read_pos_ = 0;
  std::optional<FrameHeader> pending_;
  FrameError error_ = FrameError::kNone;
};

}  // namespace sigtrack::wire

#include "sigtrack/wire/frame.hpp"

#include <algorithm>
#include <cstring>

#include "sigtrack/wire/messages.hpp"

namespace sigtrack::wire {

std::array<std::uint8_t, kFrameHeaderSize> encode_frame_header(const FrameHeader& header) {
  std::array<std::uint8_t, kFrameHeaderSize> out{};
  std::copy(kMagic.begin(), kMagic.end(), out.begin());
  out[4] = header.version;
  out[5] = header.flags;
  out[6] = static_cast<std::uint8_t>(header.type >> 8);
  out[7] = static_cast<std::uint8_t>(header.type & 0xff);
  out[8] = static_cast<std::uint8_t>(header.payload_bytes >> 24);
  out[9] = static_cast<std::uint8_t>((header.payload_bytes >> 16) & 0xff);
  out[10] = static_cast<std::uint8_t>((header.payload_bytes >> 8) & 0xff);
  out[11] = static_cast<std::uint8_t>(header.payload_bytes & 0xff);
  return out;
}

std::string encode_frame(v1::MessageType type, std::string_view payload) {
  FrameHeader header;
  header.type = static_cast<std::uint16_t>(type);
  header.payload_bytes = static_cast<std::uint32_t>(payload.size());
  const auto head = encode_frame_header(header);
  std::string frame;
  frame.reserve(kFrameHeaderSize + payload.size());
  frame.append(reinterpret_cast<const char*>(head.data()), head.size());
  frame.append(payload);
  return frame;
}

std::string encode_frame(v1::MessageType type, const google::protobuf::Message& message) {
  const std::size_t payload_bytes = message.ByteSizeLong();
  FrameHeader header;
  header.type = static_cast<std::uint16_t>(type);
  header.payload_bytes = static_cast<std::uint32_t>(payload_bytes);
  const auto head = encode_frame_header(header);
  std::string frame(kFrameHeaderSize + payload_bytes, '\0');
  std::memcpy(frame.data(), head.data(), head.size());
  message.SerializeWithCachedSizesToArray(reinterpret_cast<std::uint8_t*>(frame.data()) +
                                          kFrameHeaderSize);
  return frame;
}

const char* to_string(FrameError error) {
  switch (error) {
    case FrameError::kNone:
      return "no error";
    case FrameError::kBadMagic:
      return "bad magic";
    case FrameError::kBadVersion:
      return "unsupported protocol version";
    case FrameError::kBadFlags:
      return "reserved flag bits set";
    case FrameError::kTooLarge:
      return "frame larger than the configured maximum";
    case FrameError::kUnknownType:
      return "unknown message type";
    case FrameError::kBadPayload:
      return "payload does not parse";
  }
  return "?";
}

FrameDecoder::FrameDecoder(std::uint32_t max_payload_bytes)
    : max_payload_bytes_(max_payload_bytes) {}

bool FrameDecoder::feed(std::string_view bytes) {
  return feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                            bytes.size()));
}

bool FrameDecoder::feed(std::span<const std::uint8_t> bytes) {
  if (error_ != FrameError::kNone) return false;
  // Compact before growing so a long-lived connection does not keep consumed bytes.
  if (read_pos_ > 0 && read_pos_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(read_pos_));
    read_pos_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  // Validate a header as soon as its bytes are here, not only when the payload is complete,
  // so a bad or oversized frame is refused before we buffer its claimed length.
  if (!pending_) {
    if (buffered_bytes() >= kFrameHeaderSize) return check_header();
    // Even a partial header can be wrong: refuse junk at its first byte, not after 12.
    const std::uint8_t* p = buffer_.data() + read_pos_;
    const std::size_t n = std::min(buffered_bytes(), kMagic.size());
    if (!std::equal(p, p + n, kMagic.begin())) {
      error_ = FrameError::kBadMagic;
      return false;
    }
    if (buffered_bytes() > 4 && p[4] != kProtocolVersion) {
      error_ = FrameError::kBadVersion;
      return false;
    }
  }
  return true;
}

bool FrameDecoder::check_header() {
  const std::uint8_t* p = buffer_.data() + read_pos_;
  if (!std::equal(kMagic.begin(), kMagic.end(), p)) {
    error_ = FrameError::kBadMagic;
    return false;
  }
  FrameHeader header;
  header.version = p[4];
  header.flags = p[5];
  header.type = static_cast<std::uint16_t>((p[6] << 8) | p[7]);
  header.payload_bytes =
      (static_cast<std::uint32_t>(p[8]) << 24) | (static_cast<std::uint32_t>(p[9]) << 16) |
      (static_cast<std::uint32_t>(p[10]) << 8) | static_cast<std::uint32_t>(p[11]);
  if (header.version != kProtocolVersion) {
    error_ = FrameError::kBadVersion;
    return false;
  }
  if (header.flags != 0) {
    error_ = FrameError::kBadFlags;
    return false;
  }
  if (!is_known_type(header.type)) {
    error_ = FrameError::kUnknownType;
    return false;
  }
  if (header.payload_bytes > max_payload_bytes_) {
    error_ = FrameError::kTooLarge;
    return false;
  }
  pending_ = header;
  return true;
}

std::optional<Frame> FrameDecoder::next() {
  if (error_ != FrameError::kNone) return std::nullopt;
  if (!pending_) {
    if (buffered_bytes() < kFrameHeaderSize || !check_header()) return std::nullopt;
  }
  if (buffered_bytes() < kFrameHeaderSize + pending_->payload_bytes) return std::nullopt;
  Frame frame;
  frame.type = static_cast<v1::MessageType>(pending_->type);
  const auto* begin = buffer_.data() + read_pos_ + kFrameHeaderSize;
  frame.payload.assign(reinterpret_cast<const char*>(begin), pending_->payload_bytes);
  read_pos_ += kFrameHeaderSize + pending_->payload_bytes;
  pending_.reset();
  if (read_pos_ == buffer_.size()) {
    buffer_.clear();
    read_pos_ = 0;
  }
  return frame;
}

}  // namespace sigtrack::wire

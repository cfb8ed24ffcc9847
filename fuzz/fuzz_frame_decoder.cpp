// libFuzzer target for the wire decoder: arbitrary bytes, fed in arbitrary chunks, must never
// crash, hang or over-read; every frame it returns must re-encode to exactly the bytes it came
// from, and its payload must either parse as its type or be refused — never crash the parser.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "sigtrack/wire/frame.hpp"
#include "sigtrack/wire/messages.hpp"

using namespace sigtrack;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks the chunk size, so splits inside headers and payloads are explored.
  const std::size_t chunk = 1 + data[0] % 64;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  wire::FrameDecoder decoder(64 * 1024);
  std::string consumed;
  for (std::size_t pos = 0; pos < bytes.size(); pos += chunk) {
    if (!decoder.feed(bytes.substr(pos, chunk))) break;
    while (auto frame = decoder.next()) {
      const std::string again = wire::encode_frame(frame->type, frame->payload);
      if (bytes.substr(consumed.size(), again.size()) != again) std::abort();
      consumed += again;
      if (auto m = wire::new_message(frame->type)) (void)m->ParseFromString(frame->payload);
    }
  }
  return 0;
}

// libFuzzer: the RN2903 reply parser, version parser and line splitter on arbitrary bytes from
// the UART.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "radio/rn2903_reply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rb5::radio;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  LineAssembler lines(600);
  // Feed in two chunks, split where the first byte says, as a UART read would.
  const std::size_t split = size > 0 ? data[0] % (size + 1) : 0;
  for (auto chunk : {bytes.substr(0, split), bytes.substr(split)}) {
    for (const auto& line : lines.feed(chunk)) {
      if (line.size() > 600) __builtin_trap();
      const Rn2903Reply reply = parse_rn2903_reply(line);
      if (reply.kind == ReplyKind::malformed && reply.error.empty()) __builtin_trap();
      if (reply.kind == ReplyKind::radio_rx && (reply.data.empty() || reply.data.size() > 255))
        __builtin_trap();
      if (reply.kind == ReplyKind::version && reply.text.rfind("RN2903 ", 0) != 0) __builtin_trap();
      if (reply.kind == ReplyKind::number && reply.number >= -128 && reply.number <= 127 &&
          unwrap_rn2903_rssi(reply.number) > 0)
        __builtin_trap();
      if (const auto version = parse_rn2903_version(line)) {
        if (version->model.rfind("RN", 0) != 0 || version->major < 0) __builtin_trap();
        (void)version->number_text();
      }
    }
  }
  (void)parse_rn2903_reply(bytes);  // the whole input as one line, too
  (void)parse_rn2903_version(bytes);
  return 0;
}

#include "frame_parser.hpp"

namespace rb5::motor {

FrameParser::Result FrameParser::feed(std::uint8_t byte, Message& out) {
  if (byte != 0) {
    if (size_ < sizeof buffer_) {
      buffer_[size_++] = byte;
    } else {
      overflow_ = true;  // keep discarding until the delimiter, count once
    }
    return Result::kNone;
  }
  // Delimiter. Empty frames are allowed: senders may lead with 0x00 to flush a partial frame.
  const bool overflow = overflow_;
  const std::size_t size = size_;
  reset();
  if (overflow) {
    ++counters_.oversize;
    last_error_ = DecodeResult::kOversize;
    return Result::kError;
  }
  if (size == 0) return Result::kNone;
  const DecodeResult r = decode_frame(buffer_, size, out);
  last_error_ = r;
  switch (r) {
    case DecodeResult::kOk:
      ++counters_.ok;
      return Result::kMessage;
    case DecodeResult::kCrc:
      ++counters_.crc;
      break;
    case DecodeResult::kFraming:
    case DecodeResult::kTooShort:
      ++counters_.framing;
      break;
    case DecodeResult::kOversize:
      ++counters_.oversize;
      break;
    case DecodeResult::kVersion:
    case DecodeResult::kUnknownType:
    case DecodeResult::kLength:
    case DecodeResult::kValue:
      ++counters_.invalid;
      break;
  }
  return Result::kError;
}

}  // namespace rb5::motor

// Streaming receiver: collects bytes up to each 0x00 delimiter and decodes the frame. Any error
// is counted and the parser resynchronises at the next delimiter; it never blocks or allocates.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol.hpp"

namespace rb5::motor {

/// Receive counters (wrap modulo 2^32).
struct RxCounters {
  std::uint32_t ok = 0;
  std::uint32_t crc = 0;
  std::uint32_t framing = 0;   ///< invalid COBS or shorter than header + CRC
  std::uint32_t oversize = 0;  ///< more bytes than the largest frame before a delimiter
  std::uint32_t invalid = 0;   ///< good CRC, bad version / type / length / value
  std::uint32_t errors() const { return crc + framing + oversize + invalid; }
};

class FrameParser {
 public:
  enum class Result : std::uint8_t { kNone, kMessage, kError };

  /// Feeds one byte. kMessage: `out` holds a valid message. kError: last_error() says why.
  Result feed(std::uint8_t byte, Message& out);

  DecodeResult last_error() const { return last_error_; }
  const RxCounters& counters() const { return counters_; }
  /// Drops a partial frame (e.g. after the link was re-opened).
  void reset() {
    size_ = 0;
    overflow_ = false;
  }

 private:
  std::uint8_t buffer_[kMaxEncodedSize] = {};
  std::size_t size_ = 0;
  bool overflow_ = false;
  DecodeResult last_error_ = DecodeResult::kOk;
  RxCounters counters_;
};

}  // namespace rb5::motor

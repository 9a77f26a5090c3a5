// A serial device (a UART, a USB CDC-ACM port or a pseudo-terminal) as a byte stream with
// timeouts. Shared by the motor-controller link and the RN2903 LoRa driver. Adapter layer: no
// stage of the exploration pipeline depends on it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace rb5 {

/// Raised when a device cannot be opened or disappears; the message names the device.
class SerialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SerialOptions {
  std::string device;  ///< e.g. /dev/ttyTHS0 (Jetson UART), /dev/ttyACM0 (Teensy USB)
  int baud = 115200;   ///< 8N1, raw mode, no flow control
  /// A write that cannot complete within this time (peer not reading, device stuck) throws.
  std::chrono::milliseconds write_timeout{1000};
};

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Opens and configures the device (raw 8N1). Throws SerialError naming the device.
  /// Unsupported baud rates are rejected. Bytes already queued on the device are discarded.
  void open(const SerialOptions& options);
  void close();
  bool is_open() const { return fd_ >= 0; }
  const SerialOptions& options() const { return options_; }

  /// Writes all bytes or throws SerialError (device gone, or write_timeout elapsed).
  void write(std::span<const std::uint8_t> bytes);
  /// Reads what is available within `timeout`; returns 0 on timeout. Throws SerialError when the
  /// device is gone (hang-up, removed), after which is_open() is false.
  std::size_t read_some(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);

 private:
  [[noreturn]] void fail(const std::string& what);

  int fd_ = -1;
  SerialOptions options_;
};

/// The termios speed constant for a baud rate (e.g. 57600 -> B57600), or 0 if unsupported.
unsigned baud_to_speed(int baud);

}  // namespace rb5

// The link key on disk: 32 hex digits (one AES-128 key), comments after '#'. The file must not be
// readable or writable by group or others, as ssh insists for private keys.
#pragma once

#include <stdexcept>
#include <string>

#include "radio/cmac.hpp"

namespace rb5::radio {

/// Raised with a message that names the file and says what to do.
class KeyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Empty when the key looks random, else why it does not: every byte equal (e.g. all zero), fewer
/// than kMinDistinctKeyBytes distinct byte values, bytes in arithmetic progression
/// (000102..., 00112233...), or the two halves equal. A key from RAND_bytes fails one of these
/// with probability below 1e-12; a key typed by a person often fails them.
std::string key_weakness(const Key128& key);
inline constexpr int kMinDistinctKeyBytes = 8;

/// Parses the file's text (no I/O): exactly 32 hex digits outside comments and whitespace, and
/// not a weak key (key_weakness).
Key128 parse_key_text(const std::string& text);
std::string key_to_hex(const Key128& key);

/// Reads the key; refuses anything but a regular file, and a file whose mode lets group or
/// others read or write it.
Key128 load_key_file(const std::string& path);
/// Creates a new file (never overwrites) with mode 0600 holding a fresh random key
/// (OpenSSL RAND_bytes). Returns the key.
Key128 generate_key_file(const std::string& path);

}  // namespace rb5::radio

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

/// Parses the file's text (no I/O): exactly 32 hex digits outside comments and whitespace.
Key128 parse_key_text(const std::string& text);
std::string key_to_hex(const Key128& key);

/// Reads the key; refuses a file whose mode lets group or others read or write it.
Key128 load_key_file(const std::string& path);
/// Creates a new file (never overwrites) with mode 0600 holding a fresh random key
/// (OpenSSL RAND_bytes). Returns the key.
Key128 generate_key_file(const std::string& path);

}  // namespace rb5::radio

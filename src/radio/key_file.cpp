#include "radio/key_file.hpp"

#include <fcntl.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bitset>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "io/file_bytes.hpp"

namespace rb5::radio {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string mode_text(mode_t mode) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "%04o", static_cast<unsigned>(mode & 07777));
  return buffer;
}

}  // namespace

std::string key_weakness(const Key128& key) {
  std::bitset<256> seen;
  for (std::uint8_t b : key) seen.set(b);
  if (seen.count() == 1)
    return "every byte is " + std::to_string(key[0]) + " (an all-equal key is no secret)";
  if (seen.count() < static_cast<std::size_t>(kMinDistinctKeyBytes))
    return "only " + std::to_string(seen.count()) + " distinct byte values (a random key has " +
           "about 15; at least " + std::to_string(kMinDistinctKeyBytes) + " are required)";
  const std::uint8_t step = static_cast<std::uint8_t>(key[1] - key[0]);
  bool progression = true;
  for (std::size_t i = 2; i < key.size(); ++i)
    progression = progression && static_cast<std::uint8_t>(key[i] - key[i - 1]) == step;
  if (progression) return "the bytes count up in equal steps (a pattern, not a secret)";
  if (std::equal(key.begin(), key.begin() + 8, key.begin() + 8))
    return "the two halves are equal (a repeated pattern, not a secret)";
  return {};
}

Key128 parse_key_text(const std::string& text) {
  std::string digits;
  bool in_comment = false;
  for (char c : text) {
    if (c == '\n') in_comment = false;
    if (in_comment) continue;
    if (c == '#') {
      in_comment = true;
    } else if (hex_value(c) >= 0) {
      digits.push_back(c);
    } else if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      throw KeyFileError(std::string("key text holds a character that is not a hex digit: '") + c +
                         "'");
    }
  }
  if (digits.size() != 32)
    throw KeyFileError("key text holds " + std::to_string(digits.size()) +
                       " hex digits; an AES-128 key needs exactly 32");
  Key128 key{};
  for (std::size_t i = 0; i < key.size(); ++i)
    key[i] =
        static_cast<std::uint8_t>(hex_value(digits[2 * i]) * 16 + hex_value(digits[2 * i + 1]));
  if (const std::string weak = key_weakness(key); !weak.empty())
    throw KeyFileError("refusing a weak key: " + weak +
                       "; make a new one with: rb5 radio keygen --key FILE");
  return key;
}

std::string key_to_hex(const Key128& key) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : key) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 0xF]);
  }
  return out;
}

Key128 load_key_file(const std::string& path) {
  // Non-blocking open and a regular-file check: a FIFO would hang the reader.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw KeyFileError("cannot open key file " + path + ": " + std::strerror(errno));
  try {
    io::require_regular_file(fd, path);
  } catch (const std::runtime_error& e) {
    ::close(fd);
    throw KeyFileError(std::string("refusing key file ") + e.what());
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw KeyFileError("cannot stat key file " + path + ": " + std::strerror(err));
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    ::close(fd);
    throw KeyFileError("refusing key file " + path + ": mode " + mode_text(st.st_mode) +
                       " lets group or others access it; run: chmod 600 " + path);
  }
  std::string text;
  char buffer[512];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw KeyFileError("cannot read key file " + path + ": " + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > 4096) {
      ::close(fd);
      throw KeyFileError("key file " + path + " is larger than 4 KiB; is it the right file?");
    }
  }
  ::close(fd);
  try {
    return parse_key_text(text);
  } catch (const KeyFileError& e) {
    throw KeyFileError("key file " + path + ": " + e.what());
  }
}

Key128 generate_key_file(const std::string& path) {
  Key128 key{};
  do {
    if (RAND_bytes(key.data(), static_cast<int>(key.size())) != 1)
      throw KeyFileError("OpenSSL RAND_bytes failed: no key generated");
  } while (!key_weakness(key).empty());  // practically never repeats
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    throw KeyFileError("cannot create key file " + path + ": " + std::strerror(errno) +
                       (errno == EEXIST ? " (refusing to overwrite an existing key)" : ""));
  const std::string text = "# rb5 radio link key (AES-128), keep secret\n" + key_to_hex(key) + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());
  const bool ok = n == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw KeyFileError("cannot write key file " + path);
  return key;
}

}  // namespace rb5::radio

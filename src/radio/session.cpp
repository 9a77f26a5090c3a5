#include "radio/session.hpp"

#include <openssl/rand.h>

#include <stdexcept>
#include <string_view>
#include <vector>

namespace rb5::radio {
namespace {

void put_nonce(std::vector<std::uint8_t>& out, std::uint64_t nonce) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(nonce >> (8 * i)));
}

/// SP 800-108 counter mode, i = 1, L = 128 bits: one CMAC block is the whole output.
Key128 kdf(const Key128& root, std::string_view label, const std::vector<std::uint8_t>& context) {
  std::vector<std::uint8_t> input{0x01};
  input.insert(input.end(), label.begin(), label.end());
  input.push_back(0x00);
  input.insert(input.end(), context.begin(), context.end());
  input.push_back(0x00);
  input.push_back(0x80);
  return aes128_cmac(root, input);
}

}  // namespace

Key128 derive_join_key(const Key128& root, std::uint8_t robot_id) {
  return kdf(root, "rb5 join", {robot_id});
}

Key128 derive_session_key(const Key128& root, std::uint8_t robot_id, std::uint64_t robot_nonce,
                          std::uint64_t base_nonce) {
  std::vector<std::uint8_t> context{robot_id};
  put_nonce(context, robot_nonce);
  put_nonce(context, base_nonce);
  return kdf(root, "rb5 session", context);
}

std::uint64_t random_nonce() {
  unsigned char bytes[8];
  if (RAND_bytes(bytes, sizeof bytes) != 1)
    throw std::runtime_error("OpenSSL RAND_bytes failed: no session nonce");
  std::uint64_t nonce = 0;
  for (int i = 0; i < 8; ++i) nonce |= std::uint64_t{bytes[i]} << (8 * i);
  return nonce;
}

}  // namespace rb5::radio

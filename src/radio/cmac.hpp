// AES-128-CMAC (RFC 4493) through OpenSSL 3's EVP_MAC "CMAC".
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace rb5::radio {

using Key128 = std::array<std::uint8_t, 16>;
using Cmac128 = std::array<std::uint8_t, 16>;

/// The full 16-byte tag. Throws std::runtime_error if OpenSSL fails (it should not).
Cmac128 aes128_cmac(const Key128& key, std::span<const std::uint8_t> message);

/// Constant-time comparison of two tags of the same length.
bool tags_equal(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b);

}  // namespace rb5::radio

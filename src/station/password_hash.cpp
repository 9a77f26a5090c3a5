#include "station/password_hash.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>

#include <charconv>
#include <optional>
#include <stdexcept>
#include <vector>

namespace rb5::station {
namespace {

constexpr std::size_t kSaltBytes = 16;
constexpr std::size_t kHashBytes = 32;
constexpr std::uint64_t kMaxMemBytes = 1ull << 30;  // scrypt needs 128 r N bytes; cap at 1 GiB

std::string to_hex(const std::vector<unsigned char>& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

std::optional<std::vector<unsigned char>> from_hex(const std::string& text) {
  if (text.size() % 2 != 0) return std::nullopt;
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i < text.size(); i += 2) {
    unsigned value = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + i + 2, value, 16);
    if (ec != std::errc() || ptr != text.data() + i + 2) return std::nullopt;
    out.push_back(static_cast<unsigned char>(value));
  }
  return out;
}

std::string check_cost(const ScryptCost& c) {
  if (c.log2_n < 10 || c.log2_n > 20)
    return "log2 N " + std::to_string(c.log2_n) + " is outside 10..20";
  if (c.r < 1 || c.r > 16) return "r " + std::to_string(c.r) + " is outside 1..16";
  if (c.p < 1 || c.p > 4) return "p " + std::to_string(c.p) + " is outside 1..4";
  return {};
}

std::vector<unsigned char> scrypt(const std::string& password,
                                  const std::vector<unsigned char>& salt, const ScryptCost& c,
                                  std::size_t out_bytes) {
  std::vector<unsigned char> out(out_bytes);
  if (EVP_PBE_scrypt(password.data(), password.size(), salt.data(), salt.size(),
                     std::uint64_t{1} << c.log2_n, static_cast<std::uint64_t>(c.r),
                     static_cast<std::uint64_t>(c.p), kMaxMemBytes, out.data(), out.size()) != 1)
    throw std::runtime_error("password hash: OpenSSL scrypt failed");
  return out;
}

struct Parsed {
  ScryptCost cost;
  std::vector<unsigned char> salt;
  std::vector<unsigned char> hash;
};

/// Splits "scrypt$n$r$p$salt$hash"; error says which part is wrong.
std::optional<Parsed> parse(const std::string& stored, std::string& error) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto pos = stored.find('$', start);
    parts.push_back(
        stored.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  if (parts.size() != 6 || parts[0] != "scrypt") {
    error = "not a password hash (expected scrypt$N$r$p$salt$hash from `rb5 station adduser`)";
    return std::nullopt;
  }
  Parsed p;
  int* fields[] = {&p.cost.log2_n, &p.cost.r, &p.cost.p};
  for (int i = 0; i < 3; ++i) {
    const std::string& t = parts[static_cast<std::size_t>(i) + 1];
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), *fields[i]);
    if (ec != std::errc() || ptr != t.data() + t.size() || t.empty()) {
      error = "cost field '" + t + "' is not a number";
      return std::nullopt;
    }
  }
  if (error = check_cost(p.cost); !error.empty()) return std::nullopt;
  auto salt = from_hex(parts[4]);
  auto hash = from_hex(parts[5]);
  if (!salt || salt->size() < 8) {
    error = "salt must be at least 8 bytes of hex";
    return std::nullopt;
  }
  if (!hash || hash->size() < 16 || hash->size() > 64) {
    error = "hash must be 16..64 bytes of hex";
    return std::nullopt;
  }
  p.salt = std::move(*salt);
  p.hash = std::move(*hash);
  return p;
}

}  // namespace

std::string hash_password(const std::string& password, ScryptCost cost) {
  if (password.empty()) throw std::invalid_argument("password hash: the password is empty");
  if (auto e = check_cost(cost); !e.empty()) throw std::invalid_argument("password hash: " + e);
  std::vector<unsigned char> salt(kSaltBytes);
  if (RAND_bytes(salt.data(), static_cast<int>(salt.size())) != 1)
    throw std::runtime_error("password hash: RAND_bytes failed");
  const auto hash = scrypt(password, salt, cost, kHashBytes);
  return "scrypt$" + std::to_string(cost.log2_n) + "$" + std::to_string(cost.r) + "$" +
         std::to_string(cost.p) + "$" + to_hex(salt) + "$" + to_hex(hash);
}

std::string check_password_hash_format(const std::string& stored) {
  std::string error;
  parse(stored, error);
  return error;
}

std::optional<ScryptCost> password_hash_cost(const std::string& stored) {
  std::string error;
  const auto parsed = parse(stored, error);
  if (!parsed) return std::nullopt;
  return parsed->cost;
}

bool verify_password(const std::string& password, const std::string& stored) {
  std::string error;
  const auto parsed = parse(stored, error);
  if (!parsed) return false;
  const auto hash = scrypt(password, parsed->salt, parsed->cost, parsed->hash.size());
  return CRYPTO_memcmp(hash.data(), parsed->hash.data(), hash.size()) == 0;
}

std::string random_password(int chars) {
  if (chars < 8 || chars > 64) throw std::invalid_argument("random_password: 8..64 characters");
  // 32 symbols (no 0/o, 1/l/i): each byte's low 5 bits pick one, uniformly.
  static constexpr char kSymbols[] = "abcdefghjkmnpqrstuvwxyz23456789A";
  std::string bytes(static_cast<std::size_t>(chars), '\0');
  if (RAND_bytes(reinterpret_cast<unsigned char*>(bytes.data()), chars) != 1)
    throw std::runtime_error("random password: RAND_bytes failed");
  for (char& c : bytes) c = kSymbols[static_cast<unsigned char>(c) & 31u];
  return bytes;
}

}  // namespace rb5::station

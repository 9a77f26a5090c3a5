// Station users' passwords, stored as salted scrypt hashes (OpenSSL EVP_PBE_scrypt, RFC 7914):
// "scrypt$<log2 N>$<r>$<p>$<salt hex>$<hash hex>". Never the password itself.
#pragma once

#include <optional>
#include <string>

namespace rb5::station {

struct ScryptCost {
  int log2_n = 15;  ///< N = 2^15: about 32 MiB and 0.1 s per hash (OWASP's scrypt minimum is 2^17
                    ///< with r 8 at 128 MiB; 2^15 keeps a login cheap on a laptop). 10..20.
  int r = 8;        ///< 1..16
  int p = 1;        ///< 1..4
};

/// A new hash with a fresh 16-byte salt (RAND_bytes). Throws std::invalid_argument on a bad cost
/// or an empty password, std::runtime_error when OpenSSL fails.
std::string hash_password(const std::string& password, ScryptCost cost = {});

/// A fresh random password of `chars` (8..64) letters and digits without look-alikes (RAND_bytes),
/// for a one-off user (`rb5 explore --station`).
std::string random_password(int chars = 12);

/// Empty when `stored` is a well-formed hash, else what is wrong with it.
std::string check_password_hash_format(const std::string& stored);

/// The cost a well-formed hash was made with.
std::optional<ScryptCost> password_hash_cost(const std::string& stored);

/// Whether `password` matches `stored` (constant-time comparison). A malformed hash matches
/// nothing.
bool verify_password(const std::string& password, const std::string& stored);

}  // namespace rb5::station

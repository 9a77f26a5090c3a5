#include "radio/cmac.hpp"

#include <openssl/core_names.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include <memory>
#include <stdexcept>

namespace rb5::radio {
namespace {

struct MacDeleter {
  void operator()(EVP_MAC* mac) const { EVP_MAC_free(mac); }
};
struct CtxDeleter {
  void operator()(EVP_MAC_CTX* ctx) const { EVP_MAC_CTX_free(ctx); }
};

// Fetching the algorithm is the slow part; do it once per thread.
EVP_MAC* cmac_algorithm() {
  thread_local std::unique_ptr<EVP_MAC, MacDeleter> mac{EVP_MAC_fetch(nullptr, "CMAC", nullptr)};
  if (!mac) throw std::runtime_error("OpenSSL has no CMAC (EVP_MAC_fetch failed)");
  return mac.get();
}

}  // namespace

Cmac128 aes128_cmac(const Key128& key, std::span<const std::uint8_t> message) {
  std::unique_ptr<EVP_MAC_CTX, CtxDeleter> ctx{EVP_MAC_CTX_new(cmac_algorithm())};
  if (!ctx) throw std::runtime_error("OpenSSL: EVP_MAC_CTX_new failed");
  char cipher[] = "AES-128-CBC";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_CIPHER, cipher, 0),
                               OSSL_PARAM_END};
  if (EVP_MAC_init(ctx.get(), key.data(), key.size(), params) != 1)
    throw std::runtime_error("OpenSSL: EVP_MAC_init (AES-128-CBC CMAC) failed");
  if (EVP_MAC_update(ctx.get(), message.data(), message.size()) != 1)
    throw std::runtime_error("OpenSSL: EVP_MAC_update failed");
  Cmac128 tag{};
  std::size_t length = 0;
  if (EVP_MAC_final(ctx.get(), tag.data(), &length, tag.size()) != 1 || length != tag.size())
    throw std::runtime_error("OpenSSL: EVP_MAC_final failed");
  return tag;
}

bool tags_equal(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

}  // namespace rb5::radio

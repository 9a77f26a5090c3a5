#include "radio/cmac.hpp"

#include <gtest/gtest.h>

#include "radio/frame.hpp"

namespace rb5::radio {
namespace {

Key128 rfc4493_key() {
  return {0x2b, 0x7e, 0x15, 0x16, 0x28, 0xae, 0xd2, 0xa6,
          0xab, 0xf7, 0x15, 0x88, 0x09, 0xcf, 0x4f, 0x3c};
}

std::vector<std::uint8_t> rfc4493_message(std::size_t length) {
  const auto all = *from_hex(
      "6bc1bee22e409f96e93d7e117393172a"
      "ae2d8a571e03ac9c9eb76fac45af8e51"
      "30c81c46a35ce411e5fbc1191a0a52ef"
      "f69f2445df4f9b17ad2b417be66c3710");
  return {all.begin(), all.begin() + static_cast<std::ptrdiff_t>(length)};
}

// RFC 4493 section 4, examples 1-4.
TEST(Cmac, Rfc4493Vectors) {
  const Key128 key = rfc4493_key();
  EXPECT_EQ(to_hex(aes128_cmac(key, rfc4493_message(0))), "BB1D6929E95937287FA37D129B756746");
  EXPECT_EQ(to_hex(aes128_cmac(key, rfc4493_message(16))), "070A16B46B4D4144F79BDD9DD04A287C");
  EXPECT_EQ(to_hex(aes128_cmac(key, rfc4493_message(40))), "DFA66747DE9AE63030CA32611497C827");
  EXPECT_EQ(to_hex(aes128_cmac(key, rfc4493_message(64))), "51F0BEBF7E3B9D92FC49741779363CFE");
}

TEST(Cmac, TagsEqualIsExact) {
  const std::array<std::uint8_t, 4> a{1, 2, 3, 4};
  std::array<std::uint8_t, 4> b = a;
  EXPECT_TRUE(tags_equal(a, b));
  b[3] ^= 1;
  EXPECT_FALSE(tags_equal(a, b));
  EXPECT_FALSE(tags_equal(a, std::span<const std::uint8_t>(b).first(3)));
}

}  // namespace
}  // namespace rb5::radio

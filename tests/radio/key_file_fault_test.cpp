// Fault injection (issue 9): weak keys and a FIFO in place of the key file are refused.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "radio/key_file.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using testing::ScratchDir;

void write_file(const std::string& path, const std::string& text, mode_t mode) {
  std::ofstream(path) << text;
  ASSERT_EQ(::chmod(path.c_str(), mode), 0);
}

TEST(KeyFileFault, RefusesAllZeroAndPatternedKeys) {
  for (const char* weak : {"00000000000000000000000000000000",   // all zero
                           "ffffffffffffffffffffffffffffffff",   // all equal
                           "000102030405060708090a0b0c0d0e0f",   // counting up
                           "00112233445566778899aabbccddeeff",   // counting up in steps of 0x11
                           "0123456789abcdef0123456789abcdef",   // halves equal
                           "01010202010102020101020201010202"})  // two distinct bytes
  {
    try {
      parse_key_text(weak);
      ADD_FAILURE() << weak << " was accepted";
    } catch (const KeyFileError& e) {
      EXPECT_NE(std::string(e.what()).find("weak key"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_key_text(testing::kTestKeyHex), testing::test_key());
}

TEST(KeyFileFault, WeakKeyFileNamesThePath) {
  ScratchDir dir;
  const std::string path = dir.file("zero.key");
  write_file(path, "00000000000000000000000000000000\n", 0600);
  try {
    load_key_file(path);
    FAIL() << "an all-zero key file was accepted";
  } catch (const KeyFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(KeyFileFault, RefusesAFifoWithoutHanging) {
  ScratchDir dir;
  const std::string path = dir.file("fifo.key");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  try {
    load_key_file(path);
    FAIL() << "a FIFO was read as a key";
  } catch (const KeyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rb5::radio

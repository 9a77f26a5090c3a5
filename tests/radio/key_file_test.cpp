#include "radio/key_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "test_support.hpp"

namespace rb5::radio {
namespace {

using testing::ScratchDir;

void write_file(const std::string& path, const std::string& text, mode_t mode) {
  std::ofstream(path) << text;
  ASSERT_EQ(::chmod(path.c_str(), mode), 0);
}

TEST(KeyFile, LoadsAPrivateFileWithComments) {
  ScratchDir dir;
  const std::string path = dir.file("link.key");
  write_file(path, std::string("# test key\n") + testing::kTestKeyHex + "\n", 0600);
  EXPECT_EQ(load_key_file(path), testing::test_key());
}

TEST(KeyFile, RefusesWorldReadableFileWithAClearMessage) {
  ScratchDir dir;
  const std::string path = dir.file("link.key");
  write_file(path, std::string(testing::kTestKeyHex) + "\n", 0644);
  try {
    load_key_file(path);
    FAIL() << "a world-readable key was accepted";
  } catch (const KeyFileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("0644"), std::string::npos) << message;
    EXPECT_NE(message.find("chmod 600"), std::string::npos) << message;
  }
}

TEST(KeyFile, RefusesGroupReadableFile) {
  ScratchDir dir;
  const std::string path = dir.file("link.key");
  write_file(path, std::string(testing::kTestKeyHex) + "\n", 0640);
  EXPECT_THROW(load_key_file(path), KeyFileError);
}

TEST(KeyFile, RejectsWrongLengthAndNonHex) {
  EXPECT_THROW(parse_key_text("0011"), KeyFileError);
  EXPECT_THROW(parse_key_text(std::string(testing::kTestKeyHex) + "zz"), KeyFileError);
  EXPECT_THROW(parse_key_text(std::string(testing::kTestKeyHex) + "00"), KeyFileError);
}

TEST(KeyFile, MissingFileNamesThePath) {
  try {
    load_key_file("/nonexistent/rb5.key");
    FAIL();
  } catch (const KeyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rb5.key"), std::string::npos);
  }
}

TEST(KeyFile, GenerateCreatesMode0600AndNeverOverwrites) {
  ScratchDir dir;
  const std::string path = dir.file("new.key");
  const Key128 key = generate_key_file(path);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(load_key_file(path), key);
  EXPECT_THROW(generate_key_file(path), KeyFileError);
  const Key128 other = generate_key_file(dir.file("other.key"));
  EXPECT_NE(key, other);  // RAND_bytes: two keys colliding has probability 2^-128
}

}  // namespace
}  // namespace rb5::radio

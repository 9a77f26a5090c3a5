// Issue 9: a FIFO (or a folder, a device) given as the key file is refused at once instead of
// hanging the reader.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "radio/key_file.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

TEST(KeyFileInput, FifoFolderAndDeviceAreRefused) {
  testing::ScratchDir dir;
  const std::string fifo = dir.file("link.key");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto message = [](const std::string& path) -> std::string {
    try {
      load_key_file(path);
    } catch (const KeyFileError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  // Before the fix the first call blocked forever in open() (no writer on the FIFO).
  EXPECT_NE(message(fifo).find("is a FIFO, not a regular file"), std::string::npos)
      << message(fifo);
  const std::string folder = dir.file("keys");
  std::filesystem::create_directories(folder);
  ::chmod(folder.c_str(), 0700);
  EXPECT_NE(message(folder).find("is a directory"), std::string::npos) << message(folder);
  EXPECT_NE(message("/dev/null").find("is a character device"), std::string::npos)
      << message("/dev/null");
}

}  // namespace
}  // namespace rb5::radio

// Helpers shared by the radio tests: a scratch folder and a fixed test key.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "radio/cmac.hpp"

namespace rb5::radio::testing {

/// Random bytes (a patterned key such as 00112233... is refused by key_weakness).
inline Key128 test_key() {
  return {0x3c, 0x9a, 0x51, 0xe2, 0x07, 0xb8, 0x6d, 0xf4,
          0x20, 0x8e, 0xc7, 0x1b, 0x95, 0x4a, 0xd3, 0x66};
}
inline constexpr const char* kTestKeyHex = "3C9A51E207B86DF4208EC71B954AD366";

/// A fresh folder under the system temp dir, removed at scope exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "rb5-radio-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::filesystem::path path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace rb5::radio::testing

// Reads a whole file into memory, so that every loader parses from a byte span (and can be
// tested and fuzzed without files).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace rb5::io {

/// The file's bytes. Throws std::runtime_error "<path>: <reason>" when it cannot be read.
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path);

}  // namespace rb5::io

// Reads a whole file into memory, so that every loader parses from a byte span (and can be
// tested and fuzzed without files). Only regular files are read: a FIFO, a device or a directory
// given as a world, configuration, image or key file would hang a reader or feed it endlessly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rb5::io {

/// Opens `path` read-only without blocking (opening a FIFO with no writer would hang) and checks
/// that it is a regular file. Returns the descriptor (the caller closes it). Throws
/// std::runtime_error "<path>: <reason>" (cannot open, or "is a FIFO, not a regular file").
int open_regular_file(const std::filesystem::path& path);
/// Throws std::runtime_error "<path>: is a <kind>, not a regular file" unless `fd` (open on
/// `path`) is a regular file. For readers that open the file themselves.
void require_regular_file(int fd, const std::filesystem::path& path);

/// The file's bytes. Throws std::runtime_error "<path>: <reason>" when it cannot be read or is
/// not a regular file.
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path);
/// The same as text (YAML, JSON).
std::string read_file_text(const std::filesystem::path& path);

}  // namespace rb5::io

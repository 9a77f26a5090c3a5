#include "io/pcd.hpp"

#include <lzf.h>

#include <array>
#include <charconv>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "io/file_bytes.hpp"

namespace rb5::io {
namespace {

constexpr std::size_t kMaxPoints = 100'000'000;

struct Field {
  std::string name;
  std::size_t size_bytes = 0;
  char type = 'F';
  std::size_t count = 1;
};

struct Header {
  std::vector<Field> fields;
  std::optional<std::size_t> width, height, points;
  std::string data;
  bool viewpoint_is_identity = true;
  std::size_t data_offset = 0;  // first byte after the DATA line
};

class PcdError {
 public:
  explicit PcdError(const std::string& source) : source_(source) {}
  [[noreturn]] void operator()(const std::string& message) const {
    throw std::runtime_error(source_ + ": " + message);
  }

 private:
  const std::string& source_;
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::size_t parse_count(std::string_view word, const std::string& where, const PcdError& error) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size()) {
    error(where + ": \"" + std::string(word) + "\" is not a non-negative integer");
  }
  return v;
}

// SIZE, TYPE and COUNT as read, one entry per field, checked against FIELDS afterwards.
struct FieldColumns {
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
};

// One header line's key and values into h / columns. Returns true on the DATA line.
bool parse_header_line(const std::vector<std::string_view>& words, const std::string& where,
                       std::size_t data_offset, Header& h, FieldColumns& columns,
                       const PcdError& error) {
  const std::string_view key = words[0];
  const std::size_t n = words.size() - 1;
  if (key == "VERSION") return false;
  if (key == "FIELDS" || key == "COLUMNS") {
    h.fields.clear();
    for (std::size_t i = 1; i <= n; ++i) h.fields.push_back(Field{std::string(words[i])});
  } else if (key == "SIZE" || key == "COUNT") {
    auto& values = key == "SIZE" ? columns.sizes : columns.counts;
    values.clear();
    for (std::size_t i = 1; i <= n; ++i) values.push_back(parse_count(words[i], where, error));
  } else if (key == "TYPE") {
    columns.types.clear();
    for (std::size_t i = 1; i <= n; ++i) {
      if (words[i].size() != 1 ||
          std::string_view("FIU").find(words[i][0]) == std::string_view::npos) {
        error(where + ": type \"" + std::string(words[i]) + "\" is not F, I or U");
      }
      columns.types.push_back(words[i][0]);
    }
  } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
    if (n != 1) error(where + ": expected one value");
    const std::size_t v = parse_count(words[1], where, error);
    (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
  } else if (key == "VIEWPOINT") {
    if (n != 7) error(where + ": expected 7 values");
    static constexpr std::array<double, 7> kIdentity = {0, 0, 0, 1, 0, 0, 0};
    for (std::size_t i = 0; i < 7; ++i) {
      double v = 0.0;
      const auto [end, ec] =
          std::from_chars(words[i + 1].data(), words[i + 1].data() + words[i + 1].size(), v);
      if (ec != std::errc())
        error(where + ": \"" + std::string(words[i + 1]) + "\" is not a number");
      if (v != kIdentity[i]) h.viewpoint_is_identity = false;
    }
  } else if (key == "DATA") {
    if (n != 1) error(where + ": expected ascii, binary or binary_compressed");
    h.data = std::string(words[1]);
    if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
      error(where + ": unknown data format \"" + h.data + "\"");
    }
    h.data_offset = data_offset;
    return true;
  } else {
    error(where + ": unknown header key");
  }
  return false;
}

// SIZE / TYPE / COUNT against FIELDS, then the point counts.
void check_fields(Header& h, FieldColumns& columns, const PcdError& error) {
  if (h.fields.empty()) error("header has no FIELDS");
  if (h.fields.size() > 256)
    error("header has " + std::to_string(h.fields.size()) + " FIELDS (at most 256)");
  if (columns.counts.empty()) columns.counts.assign(h.fields.size(), 1);
  const auto check_entries = [&](const char* key, std::size_t entries) {
    if (entries != h.fields.size()) {
      error(std::string("header ") + key + " has " + std::to_string(entries) + " entries for " +
            std::to_string(h.fields.size()) + " FIELDS");
    }
  };
  check_entries("SIZE", columns.sizes.size());
  check_entries("TYPE", columns.types.size());
  check_entries("COUNT", columns.counts.size());
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const std::size_t size = columns.sizes[i], count = columns.counts[i];
    if (size != 1 && size != 2 && size != 4 && size != 8) {
      error("field " + h.fields[i].name + " has SIZE " + std::to_string(size) +
            " (expected 1, 2, 4 or 8)");
    }
    if (count < 1 || count > 4096) {
      error("field " + h.fields[i].name + " has COUNT " + std::to_string(count));
    }
    h.fields[i].size_bytes = size;
    h.fields[i].type = columns.types[i];
    h.fields[i].count = count;
  }
  if (!h.width) error("header has no WIDTH");
  if (!h.height) h.height = 1;
  if (*h.width > kMaxPoints || *h.height > kMaxPoints || *h.width * *h.height > kMaxPoints) {
    error("WIDTH x HEIGHT is more than " + std::to_string(kMaxPoints) + " points");
  }
  if (!h.points) h.points = *h.width * *h.height;
  if (*h.points != *h.width * *h.height) {
    error("POINTS " + std::to_string(*h.points) +
          " is not WIDTH x HEIGHT = " + std::to_string(*h.width * *h.height));
  }
}

Header parse_header(std::span<const std::uint8_t> bytes, const PcdError& error) {
  Header h;
  FieldColumns columns;
  std::size_t pos = 0;
  int line_number = 0;
  while (true) {
    if (pos >= bytes.size()) error("header ends before a DATA line");
    const auto* begin = reinterpret_cast<const char*>(bytes.data()) + pos;
    const void* nl = std::memchr(begin, '\n', bytes.size() - pos);
    const std::size_t len =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : bytes.size() - pos;
    pos += len + (nl ? 1 : 0);
    ++line_number;
    if (line_number > 64) error("no DATA line in the first 64 header lines (not a PCD file?)");
    const auto words = split_words(std::string_view(begin, len));
    if (words.empty() || words[0].front() == '#') continue;
    const std::string where =
        "header line " + std::to_string(line_number) + " (" + std::string(words[0]) + ")";
    if (parse_header_line(words, where, pos, h, columns, error)) break;
  }
  check_fields(h, columns, error);
  return h;
}

// Where x, y and z are in a point: field index, byte offset in a binary record, and the value
// index in an ascii line; with the sizes of a whole record.
struct XyzLayout {
  std::array<std::size_t, 3> field_index{}, record_offset{}, word_index{};
  std::size_t record_bytes = 0, words_per_point = 0;
};

XyzLayout locate_xyz(const Header& h, const PcdError& error) {
  XyzLayout l;
  std::array<bool, 3> found{};
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const Field& f = h.fields[i];
    for (std::size_t axis = 0; axis < 3; ++axis) {
      if (f.name == std::string(1, static_cast<char>('x' + axis))) {
        if (f.type != 'F' || f.size_bytes != 4 || f.count != 1) {
          error("field " + f.name + " must be one float32 (SIZE 4 TYPE F COUNT 1)");
        }
        found[axis] = true;
        l.field_index[axis] = i;
        l.record_offset[axis] = l.record_bytes;
        l.word_index[axis] = l.words_per_point;
      }
    }
    l.record_bytes += f.size_bytes * f.count;
    l.words_per_point += f.count;
  }
  if (!found[0] || !found[1] || !found[2]) error("FIELDS has no x, y and z");
  return l;
}

void read_ascii(std::span<const std::uint8_t> data, std::size_t n, const XyzLayout& l,
                std::vector<float>& xyz, const PcdError& error) {
  // Each value takes at least two characters: a file this short cannot hold n points (and a
  // lying header must not make us allocate for them).
  if ((data.size() + 1) / 2 < n * l.words_per_point) {
    error("ascii data is " + std::to_string(data.size()) + " bytes, too short for " +
          std::to_string(n) + " points of " + std::to_string(l.words_per_point) + " values");
  }
  xyz.assign(3 * n, 0.0F);
  const auto* p = reinterpret_cast<const char*>(data.data());
  const char* end = p + data.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Skip blank lines, then read words_per_point words of this point's line.
    while (p < end && (*p == '\n' || *p == '\r' || *p == ' ' || *p == '\t')) ++p;
    if (p == end)
      error("ascii data ends at point " + std::to_string(i) + " of " + std::to_string(n));
    const char* line_end =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (line_end == nullptr) line_end = end;
    const auto words = split_words(std::string_view(p, static_cast<std::size_t>(line_end - p)));
    if (words.size() != l.words_per_point) {
      error("ascii point " + std::to_string(i) + " has " + std::to_string(words.size()) +
            " values, expected " + std::to_string(l.words_per_point));
    }
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const std::string_view w = words[l.word_index[axis]];
      float v = 0.0F;
      const auto [stop, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
      if (ec != std::errc() || stop != w.data() + w.size()) {
        error("ascii point " + std::to_string(i) + ": \"" + std::string(w) + "\" is not a number");
      }
      xyz[3 * i + axis] = v;
    }
    p = line_end;
  }
}

void read_binary(std::span<const std::uint8_t> data, std::size_t n, const XyzLayout& l,
                 std::vector<float>& xyz, const PcdError& error) {
  if (data.size() < n * l.record_bytes) {
    error("binary data is " + std::to_string(data.size()) + " bytes, expected " +
          std::to_string(n * l.record_bytes) + " (" + std::to_string(n) + " points of " +
          std::to_string(l.record_bytes) + " bytes): truncated");
  }
  xyz.assign(3 * n, 0.0F);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      std::memcpy(&xyz[3 * i + axis], data.data() + i * l.record_bytes + l.record_offset[axis],
                  sizeof(float));
    }
  }
}

// binary_compressed: two uint32 sizes, then LZF of the fields one after another.
void read_binary_compressed(std::span<const std::uint8_t> data, const Header& h, const XyzLayout& l,
                            std::vector<float>& xyz, const PcdError& error) {
  const std::size_t n = *h.points;
  if (data.size() < 8) error("binary_compressed data is truncated before its sizes");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, data.data(), 4);
  std::memcpy(&uncompressed, data.data() + 4, 4);
  if (compressed > data.size() - 8) {
    error("binary_compressed data says " + std::to_string(compressed) +
          " compressed bytes but only " + std::to_string(data.size() - 8) + " follow: truncated");
  }
  if (uncompressed != n * l.record_bytes) {
    error("binary_compressed data says " + std::to_string(uncompressed) +
          " uncompressed bytes, expected " + std::to_string(n * l.record_bytes));
  }
  // LZF expands at most about 100-fold: a larger claim is a corrupt (or hostile) header.
  if (uncompressed > std::size_t{compressed} * 100 + 1024) {
    error("binary_compressed data says " + std::to_string(uncompressed) +
          " uncompressed bytes from " + std::to_string(compressed) + ": not plausible for LZF");
  }
  std::vector<std::uint8_t> raw(uncompressed);
  xyz.assign(3 * n, 0.0F);
  if (uncompressed > 0) {
    const unsigned got = lzf_decompress(data.data() + 8, compressed, raw.data(), uncompressed);
    if (got != uncompressed) {
      error("binary_compressed data is corrupt (LZF gave " + std::to_string(got) + " of " +
            std::to_string(uncompressed) + " bytes)");
    }
  }
  // Field f's values for all points sit together, after all earlier fields' values.
  std::array<std::size_t, 3> field_start{};
  std::size_t start = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      if (l.field_index[axis] == i) field_start[axis] = start;
    }
    start += n * h.fields[i].size_bytes * h.fields[i].count;
  }
  for (std::size_t axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < n; ++i) {
      std::memcpy(&xyz[3 * i + axis], raw.data() + field_start[axis] + 4 * i, sizeof(float));
    }
  }
}

}  // namespace

PointCloudXyz parse_pcd(std::span<const std::uint8_t> bytes, const std::string& source_name) {
  const PcdError error(source_name);
  const Header h = parse_header(bytes, error);
  const XyzLayout layout = locate_xyz(h, error);
  PointCloudXyz cloud;
  cloud.width = *h.width;
  cloud.height = *h.height;
  cloud.viewpoint_is_identity = h.viewpoint_is_identity;
  const std::span<const std::uint8_t> data = bytes.subspan(h.data_offset);
  if (h.data == "ascii") {
    read_ascii(data, *h.points, layout, cloud.xyz, error);
  } else if (h.data == "binary") {
    read_binary(data, *h.points, layout, cloud.xyz, error);
  } else {
    read_binary_compressed(data, h, layout, cloud.xyz, error);
  }
  return cloud;
}

PointCloudXyz load_pcd(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return parse_pcd(bytes, path.string());
}

}  // namespace rb5::io

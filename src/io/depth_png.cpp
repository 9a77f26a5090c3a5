#include "io/depth_png.hpp"

#include <png.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "common/depth_image_limits.hpp"
#include "io/file_bytes.hpp"

namespace rb5::io {
namespace {

// Deflate's largest expansion (258-byte matches coded in 2 bits, RFC 1951): ~1032 to 1.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

// libpng reports errors by longjmp. Everything that owns memory lives in the caller of
// read_png(), so the jump skips no destructor.
struct PngReadState {
  std::span<const std::uint8_t> bytes;
  std::size_t offset = 0;
  char error[256] = {};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngReadState*>(png_get_error_ptr(png));
  if (state->error[0] == '\0') std::snprintf(state->error, sizeof state->error, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp /*png*/, png_const_charp /*message*/) {}

void read_from_memory(png_structp png, png_bytep out, png_size_t length) {
  auto* state = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (state->bytes.size() - state->offset < length) {
    std::snprintf(state->error, sizeof state->error,
                  "truncated: needed %zu more bytes at byte %zu of %zu", length, state->offset,
                  state->bytes.size());
    png_error(png, state->error);
  }
  std::memcpy(out, state->bytes.data() + state->offset, length);
  state->offset += length;
}

// Returns false with state.error set. No locals with destructors (see PngReadState).
bool read_png(png_structp png, png_infop info, PngReadState& state, DepthImage& image) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, &state, read_from_memory);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  if (bit_depth != 16 || color_type != PNG_COLOR_TYPE_GRAY) {
    const char* type = color_type == PNG_COLOR_TYPE_GRAY         ? "greyscale"
                       : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? "greyscale+alpha"
                       : color_type == PNG_COLOR_TYPE_RGB        ? "RGB"
                       : color_type == PNG_COLOR_TYPE_RGB_ALPHA  ? "RGBA"
                       : color_type == PNG_COLOR_TYPE_PALETTE    ? "palette"
                                                                 : "unknown";
    std::snprintf(state.error, sizeof state.error,
                  "not a depth image: %d-bit %s, expected 16-bit greyscale", bit_depth, type);
    return false;
  }
  // 4096 x 4096 (32 MB, kMaxDepthImageSidePx) is far above any depth camera and keeps a lying
  // header from making us allocate gigabytes.
  const auto max_side = static_cast<png_uint_32>(kMaxDepthImageSidePx);
  if (width == 0 || height == 0 || width > max_side || height > max_side) {
    std::snprintf(state.error, sizeof state.error, "image size %u x %u is not in [1, %u]",
                  static_cast<unsigned>(width), static_cast<unsigned>(height),
                  static_cast<unsigned>(max_side));
    return false;
  }
  // Deflate expands at most 1032-fold: a file too small for its claimed rows (a filter byte and
  // 2 bytes a pixel each) is truncated or lying; say so before allocating for it.
  const std::uint64_t raw_bytes = (std::uint64_t{width} * 2U + 1U) * height;
  if (raw_bytes > kMaxDeflateRatio * state.bytes.size()) {
    std::snprintf(state.error, sizeof state.error,
                  "image size %u x %u needs %llu bytes of image data, more than a %zu-byte PNG "
                  "can hold (truncated or corrupt header)",
                  static_cast<unsigned>(width), static_cast<unsigned>(height),
                  static_cast<unsigned long long>(raw_bytes), state.bytes.size());
    return false;
  }
  // PNG stores 16-bit samples big-endian; ask libpng for host order.
  if constexpr (std::endian::native == std::endian::little) png_set_swap(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<png_size_t>(width) * 2U) {
    std::snprintf(state.error, sizeof state.error, "unexpected row size");
    return false;
  }
  image.width_px = static_cast<int>(width);
  image.height_px = static_cast<int>(height);
  image.depth.assign(static_cast<std::size_t>(width) * height, 0);
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 y = 0; y < height; ++y) {
      png_read_row(png, reinterpret_cast<png_bytep>(image.depth.data() + std::size_t{y} * width),
                   nullptr);
    }
  }
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

DepthImage decode_depth_png(std::span<const std::uint8_t> bytes, const std::string& source_name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) {
    throw std::runtime_error(source_name + ": not a PNG file (bad signature)");
  }
  PngReadState state;
  state.bytes = bytes;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  if (png == nullptr) throw std::runtime_error(source_name + ": cannot create a PNG reader");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error(source_name + ": cannot create a PNG reader");
  }
  DepthImage image;
  const bool ok = read_png(png, info, state, image);
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw std::runtime_error(source_name + ": " + state.error);
  return image;
}

DepthImage load_depth_png(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return decode_depth_png(bytes, path.string());
}

}  // namespace rb5::io

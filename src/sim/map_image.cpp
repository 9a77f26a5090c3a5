#include "sim/map_image.hpp"

#include <png.h>

#include <array>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "sim/world.hpp"

namespace rb5::sim {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw WorldError(file + ": " + what);
}

std::uintmax_t file_size(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot read the file size: " + ec.message());
  return size;
}

// Refuses a claimed size above the limit before anything is allocated.
std::size_t checked_pixels(const std::string& path, std::uint64_t width, std::uint64_t height) {
  if (width == 0 || height == 0) fail(path, "image has no pixels");
  if (width > 100000 || height > 100000 || width * height > kMaxMapPixels) {
    fail(path, "image claims " + std::to_string(width) + " x " + std::to_string(height) +
                   " px, more than the limit of " + std::to_string(kMaxMapPixels) + " px");
  }
  return static_cast<std::size_t>(width * height);
}

// --- netpbm -----------------------------------------------------------------------------------

// Header token reader: skips whitespace and '#' comments.
bool next_token(std::istream& in, std::string& token) {
  token.clear();
  int c = in.get();
  while (c != EOF) {
    if (c == '#') {
      while (c != EOF && c != '\n') c = in.get();
    } else if (std::isspace(c)) {
      c = in.get();
    } else {
      break;
    }
  }
  while (c != EOF && !std::isspace(c) && c != '#') {
    token.push_back(static_cast<char>(c));
    if (token.size() > 20) break;  // no header number is that long
    c = in.get();
  }
  if (c == '#') in.unget();
  return !token.empty();
}

int parse_positive(const std::string& token, const std::string& file, const char* what) {
  try {
    std::size_t used = 0;
    const long v = std::stol(token, &used);
    if (used != token.size() || v <= 0 || v > 100000) throw std::invalid_argument(what);
    return static_cast<int>(v);
  } catch (const std::exception&) {
    fail(file, std::string("bad netpbm header: ") + what + " '" + token + "'");
  }
}

MapImage read_netpbm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the image");
  std::string magic, tw, th, tm;
  next_token(in, magic);
  const bool binary = magic == "P5" || magic == "P6";
  MapImage img;
  img.channels = magic == "P6" || magic == "P3" ? 3 : 1;
  if (!next_token(in, tw) || !next_token(in, th) || !next_token(in, tm)) {
    fail(path, "truncated netpbm header");
  }
  img.width = parse_positive(tw, path, "width");
  img.height = parse_positive(th, path, "height");
  const int maxval = parse_positive(tm, path, "maxval");
  if (maxval > 65535) fail(path, "netpbm maxval above 65535");
  const std::size_t n = checked_pixels(path, static_cast<std::uint64_t>(img.width),
                                       static_cast<std::uint64_t>(img.height)) *
                        static_cast<std::size_t>(img.channels);
  const std::streamoff here = in.tellg();  // -1 when the header ran into the end of the file
  const std::uintmax_t size = file_size(path);
  const std::uintmax_t left = here < 0 || static_cast<std::uintmax_t>(here) > size
                                  ? 0
                                  : size - static_cast<std::uintmax_t>(here);
  const std::size_t bytes = maxval > 255 ? 2 : 1;
  // Binary: every sample is stored; ASCII: every sample takes a digit and a separator.
  const std::uintmax_t need = binary ? n * bytes : 2 * n - 1;
  if (left < need) {
    fail(path, std::string("truncated ") + (binary ? "binary" : "ASCII") + " netpbm data (" + tw +
                   " x " + th + " px need " + (binary ? "" : "at least ") + std::to_string(need) +
                   " bytes, the file has " + std::to_string(left) + ")");
  }
  img.pixels.resize(n);
  const auto scale = [maxval](int v) {
    return static_cast<std::uint8_t>(maxval == 255 ? v : (v * 255 + maxval / 2) / maxval);
  };
  if (binary) {
    std::vector<unsigned char> raw(n * bytes);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<std::size_t>(in.gcount()) != raw.size()) {
      fail(path, "truncated netpbm data (expected " + std::to_string(raw.size()) + " bytes, got " +
                     std::to_string(in.gcount()) + ")");
    }
    for (std::size_t i = 0; i < n; ++i) {
      int v = bytes == 2 ? (raw[2 * i] << 8) | raw[2 * i + 1] : raw[i];
      if (v > maxval) v = maxval;
      img.pixels[i] = scale(v);
    }
  } else {
    std::string tok;
    for (std::size_t i = 0; i < n; ++i) {
      if (!next_token(in, tok)) fail(path, "truncated ASCII netpbm data");
      int v = 0;
      try {
        v = std::stoi(tok);
      } catch (const std::exception&) {
        fail(path, "bad ASCII netpbm sample '" + tok + "'");
      }
      if (v < 0 || v > maxval) fail(path, "ASCII netpbm sample " + tok + " outside 0..maxval");
      img.pixels[i] = scale(v);
    }
  }
  return img;
}

// --- PNG --------------------------------------------------------------------------------------

// zlib's deflate cannot compress by more than 1032:1, so a PNG's decoded data is at most this
// many times its file size: a larger claim is a lie (or a corrupt header) caught before decoding.
constexpr std::uint64_t kDeflateMaxRatio = 1032;

struct PngState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::FILE* file = nullptr;
  char message[256] = {};
  ~PngState() {
    if (png != nullptr) png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    if (file != nullptr) std::fclose(file);
  }
};

void png_error_to_state(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", msg);
  png_longjmp(png, 1);
}

void png_ignore_warning(png_structp, png_const_charp) {}

// Decodes into `img` (owned by the caller, so it is in memory across the longjmp); returns false
// with state.message set on a libpng error, or throws WorldError for a refused size.
bool decode_png(const std::string& path, PngState& state, MapImage& img,
                std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(state.png))) return false;
  png_init_io(state.png, state.file);
  png_read_info(state.png, state.info);
  const png_uint_32 width = png_get_image_width(state.png, state.info);
  const png_uint_32 height = png_get_image_height(state.png, state.info);
  const int colour = png_get_color_type(state.png, state.info);
  const int depth = png_get_bit_depth(state.png, state.info);
  checked_pixels(path, width, height);
  const std::uint64_t stored_bytes =
      static_cast<std::uint64_t>(height) * (1 + png_get_rowbytes(state.png, state.info));
  if (stored_bytes > kDeflateMaxRatio * file_size(path)) {
    fail(path, "PNG claims " + std::to_string(width) + " x " + std::to_string(height) +
                   " px, more than a file of " + std::to_string(file_size(path)) +
                   " bytes can hold (deflate compresses at most 1032:1)");
  }
  // Raw sample values: no png_set_gamma / png_set_alpha_mode, so neither gAMA nor its absence
  // changes a value (libpng's simplified API turns map_saver's 205 into 231 for some files).
  png_set_strip_16(state.png);  // the high byte, as SDL_image does
  png_set_packing(state.png);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(state.png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(state.png);
  const bool trns = png_get_valid(state.png, state.info, PNG_INFO_tRNS) != 0;
  if (trns) png_set_tRNS_to_alpha(state.png);
  // Grey with alpha becomes RGBA, as SDL_image (map_server) and GraphicsMagick (nav2) see it:
  // then trinary mode averages g, g, g and alpha, so opaque black is occupied.
  if ((colour == PNG_COLOR_TYPE_GRAY && trns) || colour == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_gray_to_rgb(state.png);
  }
  png_set_interlace_handling(state.png);
  png_read_update_info(state.png, state.info);
  const std::size_t row_bytes = png_get_rowbytes(state.png, state.info);
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.channels = png_get_channels(state.png, state.info);
  if (img.channels == 2 || row_bytes != static_cast<std::size_t>(img.channels) * width) {
    std::snprintf(state.message, sizeof state.message, "unexpected PNG layout");
    return false;
  }
  img.has_alpha = img.channels == 4;
  img.pixels.resize(row_bytes * height);
  rows.resize(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = img.pixels.data() + row_bytes * y;
  png_read_image(state.png, rows.data());
  png_read_end(state.png, nullptr);
  return true;
}

MapImage read_png(const std::string& path) {
  PngState state;
  state.file = std::fopen(path.c_str(), "rb");
  if (state.file == nullptr) fail(path, "cannot open the image");
  state.png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, png_error_to_state, png_ignore_warning);
  if (state.png != nullptr) state.info = png_create_info_struct(state.png);
  if (state.png == nullptr || state.info == nullptr) fail(path, "cannot start libpng");
  png_set_user_limits(state.png, 100000, 100000);
  png_set_chunk_malloc_max(state.png, 8u << 20);  // text and ICC chunks, not the image data
  MapImage img;
  std::vector<png_bytep> rows;  // here, not in decode_png: a longjmp must not skip a destructor
  if (!decode_png(path, state, img, rows))
    fail(path, std::string("cannot decode PNG: ") + state.message);
  return img;
}

// --- BMP --------------------------------------------------------------------------------------

std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
std::uint16_t le16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | p[1] << 8);
}

// Uncompressed Windows BMP (BITMAPINFOHEADER or later): colours come out as RGB (palettes are
// looked up), the padding byte of 32-bit pixels is ignored.
MapImage read_bmp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the image");
  const std::uintmax_t size = file_size(path);
  std::array<unsigned char, 54> h{};
  in.read(reinterpret_cast<char*>(h.data()), h.size());
  if (in.gcount() != static_cast<std::streamsize>(h.size())) fail(path, "truncated BMP header");
  const std::uint32_t offset = le32(&h[10]), header = le32(&h[14]);
  const auto width = static_cast<std::int32_t>(le32(&h[18]));
  const auto height_signed = static_cast<std::int32_t>(le32(&h[22]));
  const int bits = le16(&h[28]);
  const std::uint32_t compression = le32(&h[30]);
  std::uint32_t palette_size = le32(&h[46]);
  if (header < 40) fail(path, "unsupported BMP (OS/2 header of " + std::to_string(header) + ")");
  if (compression != 0) {
    fail(path, "unsupported BMP compression " + std::to_string(compression) +
                   " (uncompressed BI_RGB only)");
  }
  if (bits != 1 && bits != 4 && bits != 8 && bits != 24 && bits != 32) {
    fail(path, "unsupported BMP depth of " + std::to_string(bits) + " bits");
  }
  if (width <= 0 || height_signed == 0 || height_signed == INT32_MIN) {
    fail(path, "bad BMP size " + std::to_string(width) + " x " + std::to_string(height_signed));
  }
  const bool top_down = height_signed < 0;
  const std::uint32_t height =
      static_cast<std::uint32_t>(top_down ? -height_signed : height_signed);
  const std::size_t n =
      checked_pixels(path, static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height));
  const std::uint64_t stride = (static_cast<std::uint64_t>(width) * bits + 31) / 32 * 4;
  if (offset > size || size - offset < stride * height) {
    fail(path, "truncated BMP data (" + std::to_string(width) + " x " + std::to_string(height) +
                   " px need " + std::to_string(stride * height) + " bytes after offset " +
                   std::to_string(offset) + ", the file has " + std::to_string(size) + ")");
  }
  if (bits <= 8 && (palette_size == 0 || palette_size > (1u << bits))) palette_size = 1u << bits;
  std::vector<unsigned char> palette(bits <= 8 ? 4 * palette_size : 0);
  if (!palette.empty()) {
    in.seekg(14 + header);
    in.read(reinterpret_cast<char*>(palette.data()), static_cast<std::streamsize>(palette.size()));
    if (in.gcount() != static_cast<std::streamsize>(palette.size())) {
      fail(path, "truncated BMP palette");
    }
  }
  MapImage img;
  img.width = width;
  img.height = static_cast<int>(height);
  img.channels = 3;
  img.pixels.assign(3 * n, 0);
  std::vector<unsigned char> row(stride);
  in.seekg(offset);
  for (std::uint32_t r = 0; r < height; ++r) {
    in.read(reinterpret_cast<char*>(row.data()), static_cast<std::streamsize>(stride));
    if (in.gcount() != static_cast<std::streamsize>(stride)) fail(path, "truncated BMP data");
    const std::uint32_t y = top_down ? r : height - 1 - r;  // bottom-up unless height < 0
    std::uint8_t* out = img.pixels.data() + 3 * static_cast<std::size_t>(y) * img.width;
    for (std::int32_t x = 0; x < width; ++x, out += 3) {
      const unsigned char* bgr = nullptr;
      if (bits >= 24) {
        bgr = &row[static_cast<std::size_t>(x) * (bits / 8)];
      } else {
        const std::size_t bit = static_cast<std::size_t>(x) * bits;
        const unsigned index = (row[bit / 8] >> (8 - bits - bit % 8)) & ((1u << bits) - 1);
        if (index >= palette_size) fail(path, "BMP palette index out of range");
        bgr = &palette[4 * index];
      }
      out[0] = bgr[2];
      out[1] = bgr[1];
      out[2] = bgr[0];
    }
  }
  return img;
}

}  // namespace

MapImage read_map_image(const std::string& image_path) {
  std::error_code ec;
  if (!std::filesystem::exists(image_path, ec)) {
    fail(image_path, "missing image (cannot open the file)");
  }
  if (!std::filesystem::is_regular_file(image_path, ec)) fail(image_path, "not a regular file");
  std::ifstream probe(image_path, std::ios::binary);
  if (!probe) fail(image_path, "missing image (cannot open the file)");
  unsigned char sig[8] = {};
  probe.read(reinterpret_cast<char*>(sig), 8);
  const std::streamsize got = probe.gcount();
  if (got >= 2 && sig[0] == 'P' && std::strchr("2356", sig[1]) != nullptr && sig[1] != 0) {
    return read_netpbm(image_path);
  }
  if (got == 8 && png_sig_cmp(sig, 0, 8) == 0) return read_png(image_path);
  if (got >= 2 && sig[0] == 'B' && sig[1] == 'M') return read_bmp(image_path);
  fail(image_path, "unsupported image format (PGM/PPM P2/P3/P5/P6, PNG or BMP)");
}

}  // namespace rb5::sim

// Issue 9, bounded inputs: map images whose headers claim more pixels than the file can hold or
// than kMaxMapPixels are refused with a clear error before the pixel buffer is allocated. This
// binary replaces operator new to record the largest single allocation made while loading.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include "sim/map_image.hpp"
#include "sim/world.hpp"
#include "test_files.hpp"

namespace {
std::atomic<std::size_t> g_largest_allocation{0};
}  // namespace

void* operator new(std::size_t size) {
  std::size_t seen = g_largest_allocation.load();
  while (size > seen && !g_largest_allocation.compare_exchange_weak(seen, size)) {
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// The replacement pair is malloc/free by design; GCC 12, seeing the two inlined into gtest's
// `new TestClass`, takes free() for a mismatch with operator new (-Wmismatched-new-delete).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop

namespace rb5::sim {
namespace {

using testing::TempDir;

// Loads and expects a WorldError containing `what`, with no allocation above 1 MB on the way.
void expect_refused(const std::string& path, const std::string& what) {
  g_largest_allocation = 0;
  try {
    read_map_image(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_LT(g_largest_allocation.load(), std::size_t{1} << 20) << path;
}

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// A valid small PNG (grey, all zero) whose IHDR then claims width x height (CRC fixed up): what
// a hostile file looks like to the decoder.
std::string png_claiming(const TempDir& dir, const std::string& name, std::uint32_t width,
                         std::uint32_t height) {
  std::vector<std::uint8_t> zeros(64 * 64, 0);
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = 64;
  img.height = 64;
  img.format = PNG_FORMAT_GRAY;
  png_image_write_to_file(&img, dir.file(name).c_str(), 0, zeros.data(), 0, nullptr);
  std::fstream f(dir.file(name), std::ios::binary | std::ios::in | std::ios::out);
  std::array<unsigned char, 33> head{};
  f.read(reinterpret_cast<char*>(head.data()), head.size());
  const auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) head[at + static_cast<std::size_t>(k)] = (v >> (24 - 8 * k)) & 0xff;
  };
  put32(16, width);
  put32(20, height);
  put32(29, crc32(&head[12], 17));  // over "IHDR" and its 13 data bytes
  f.seekp(0);
  f.write(reinterpret_cast<const char*>(head.data()), head.size());
  return dir.file(name);
}

TEST(MapImageLimits, PgmClaimingTenGigapixelsIsRefusedBeforeAllocating) {
  TempDir dir;
  // The 121-byte PGM: 100000 x 100000 px (20 GB as the loader's buffers were).
  const std::string path =
      dir.write("huge.pgm", "P5\n100000 100000\n255\n" + std::string(100, 'x'));
  expect_refused(path, "more than the limit of 25000000 px");
}

TEST(MapImageLimits, NetpbmClaimingMoreThanTheFileHoldsIsRefused) {
  TempDir dir;
  // Under the pixel limit, but 16 M samples cannot fit in 100 bytes.
  expect_refused(dir.write("big.pgm", "P5\n4000 4000\n255\n" + std::string(100, 'x')),
                 "truncated binary netpbm data (4000 x 4000 px need 16000000 bytes");
  expect_refused(dir.write("big16.pgm", "P5\n3000 3000\n65535\n" + std::string(100, 'x')),
                 "need 18000000 bytes");
  expect_refused(dir.write("header_only.pgm", "P5\n4000 4000\n255"), "the file has 0)");
  expect_refused(dir.write("ascii.pgm", "P2\n4000 4000\n255\n0 0 0 0\n"),
                 "truncated ASCII netpbm data");
  expect_refused(dir.write("big.ppm", "P6\n3000 3000\n255\n" + std::string(100, 'x')),
                 "need 27000000 bytes");
}

TEST(MapImageLimits, PngClaimingMoreThanDeflateCanHoldIsRefused) {
  TempDir dir;
  // Under the pixel limit (20 M px) but a ~100-byte file cannot inflate to 20 MB.
  expect_refused(png_claiming(dir, "small.png", 5000, 4000), "deflate compresses at most 1032:1");
  // Above the limit (the decompression bomb's 3 GB): refused from the header alone.
  expect_refused(png_claiming(dir, "bomb.png", 60000, 50000), "more than the limit");
  // The unmodified file still loads: the check is not in the way of real images.
  g_largest_allocation = 0;
  const MapImage ok = read_map_image(png_claiming(dir, "ok.png", 64, 64));
  EXPECT_EQ(ok.width, 64);
  EXPECT_EQ(ok.pixels.size(), 64u * 64u);
}

TEST(MapImageLimits, BmpClaimingMoreThanTheFileHoldsIsRefused) {
  TempDir dir;
  std::array<unsigned char, 64> h{};
  const auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) h[at + static_cast<std::size_t>(k)] = (v >> (8 * k)) & 0xff;
  };
  h[0] = 'B';
  h[1] = 'M';
  put32(10, 54);
  put32(14, 40);
  put32(18, 4000);
  put32(22, 4000);
  h[26] = 1;
  h[28] = 24;
  expect_refused(dir.write("big.bmp", std::string(h.begin(), h.end())), "truncated BMP data");
  put32(18, 90000);
  put32(22, 90000);
  expect_refused(dir.write("huge.bmp", std::string(h.begin(), h.end())), "more than the limit");
}

TEST(MapImageLimits, NotARegularFileIsRefused) {
  TempDir dir;
  expect_refused(dir.file(""), "not a regular file");  // the folder itself
}

}  // namespace
}  // namespace rb5::sim

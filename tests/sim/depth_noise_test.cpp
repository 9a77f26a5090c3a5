// The camera's noise row: the AVX2 build gives the same bytes as the portable one, and both give
// what the per-pixel rule gives (noise, then 0 when dropped, then 0 outside [min, max] range).
#include "sim/depth_noise.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "sim/cpu_features.hpp"

namespace rb5::sim {
namespace {

// The rule as DepthCamera applied it pixel by pixel before the row loop was made branch-free.
std::uint16_t reference_pixel(const NoiseRow& row, float z, std::size_t u) {
  const std::uint64_t r = mix64(row.first_key + u * kNoiseGolden);
  const float g = row.gaussian_table[r & (kNoiseTableSize - 1)] +
                  row.gaussian_table[(r >> kNoiseTableBits) & (kNoiseTableSize - 1)];
  z += row.sigma_per_m2 * z * z * g;
  if (static_cast<std::uint32_t>((r >> 24) & 0xFFFFFF) < row.drop_threshold) z = 0.0f;
  return z >= row.min_range_m && z <= row.max_range_m
             ? static_cast<std::uint16_t>(std::min(65535.0f, z * row.inv_scale + 0.5f))
             : std::uint16_t{0};
}

// Depths from 0 (no return) through the blind range and the working range to past the maximum,
// with odd widths so that the vector loops' tails run too.
std::vector<float> test_depths(std::size_t width) {
  std::vector<float> z(width);
  for (std::size_t u = 0; u < width; ++u) {
    z[u] = u % 7 == 0 ? 0.0f : 0.0173f * static_cast<float>(u % 677);  // 0 .. 11.7 m
  }
  return z;
}

NoiseRow test_row(const std::vector<float>& table, std::uint64_t key) {
  NoiseRow row;
  row.gaussian_table = table.data();
  row.first_key = key;
  row.sigma_per_m2 = 0.0075f;
  row.drop_threshold = static_cast<std::uint32_t>(0.02 * 16777216.0);
  row.min_range_m = 0.3f;
  row.max_range_m = 10.0f;
  row.inv_scale = 1000.0f;
  return row;
}

TEST(DepthNoise, TheRowLoopGivesWhatThePerPixelRuleGives) {
  const std::vector<float> table = make_gaussian_table();
  for (const std::size_t width : {std::size_t{1}, std::size_t{13}, std::size_t{640}}) {
    const std::vector<float> z = test_depths(width);
    for (const std::uint64_t key : {0ull, 12345ull, 0xFFFFFFFFFFFFFFF0ull}) {
      const NoiseRow row = test_row(table, key);
      std::vector<std::uint16_t> out(width, 7);
      noisy_row_portable(row, z.data(), out.data(), width);
      std::size_t dropped = 0;
      for (std::size_t u = 0; u < width; ++u) {
        ASSERT_EQ(out[u], reference_pixel(row, z[u], u)) << "pixel " << u << ", z " << z[u];
        dropped += z[u] >= 0.5f && z[u] <= 5.0f && out[u] == 0 ? 1 : 0;
      }
      if (width == 640) {
        EXPECT_LT(dropped, 40u);  // 2 % of the ~220 in-range pixels, not all of them
      }
    }
  }
}

TEST(DepthNoise, TheAvx2BuildGivesTheSameBytesAsThePortableOne) {
  if (!avx2_available()) GTEST_SKIP() << "this CPU has no AVX2";
  const std::vector<float> table = make_gaussian_table();
  for (const std::size_t width : {std::size_t{1}, std::size_t{13}, std::size_t{640}}) {
    const std::vector<float> z = test_depths(width);
    for (std::uint64_t key = 0; key < 50; ++key) {
      const NoiseRow row = test_row(table, mix64(key));
      std::vector<std::uint16_t> portable(width), avx2(width);
      noisy_row_portable(row, z.data(), portable.data(), width);
      noisy_row_avx2(row, z.data(), avx2.data(), width);
      ASSERT_EQ(portable, avx2) << "width " << width << ", key " << key;
    }
  }
}

TEST(DepthNoise, TheAvx512BuildGivesTheSameBytesAsThePortableOne) {
  if (!avx512_available()) GTEST_SKIP() << "this CPU has no AVX-512 (F, DQ, VL, BW)";
  const std::vector<float> table = make_gaussian_table();
  for (const std::size_t width : {std::size_t{1}, std::size_t{13}, std::size_t{640}}) {
    const std::vector<float> z = test_depths(width);
    for (std::uint64_t key = 0; key < 50; ++key) {
      const NoiseRow row = test_row(table, mix64(key));
      std::vector<std::uint16_t> portable(width), avx512(width);
      noisy_row_portable(row, z.data(), portable.data(), width);
      noisy_row_avx512(row, z.data(), avx512.data(), width);
      ASSERT_EQ(portable, avx512) << "width " << width << ", key " << key;
    }
  }
}

}  // namespace
}  // namespace rb5::sim

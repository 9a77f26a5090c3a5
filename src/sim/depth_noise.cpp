#include "sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/cpu_features.hpp"

namespace rb5::sim {

namespace {

constexpr std::uint64_t kTableMask = kNoiseTableSize - 1;

// Phi^-1(p) of the standard normal, by bisection on erfc (only at construction).
double normal_quantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The row loop, branch-free so that it vectorises: a dropped pixel or one outside the range is a
// select, not a jump. (The same values as "z = 0 when dropped, then 0 outside [min, max]": a
// dropped 0 is below min_range_m > 0.)
[[gnu::always_inline]] inline void row_loop(const NoiseRow& row, const float* __restrict z_m,
                                            std::uint16_t* __restrict out, std::size_t width) {
  const float* __restrict table = row.gaussian_table;
  for (std::size_t u = 0; u < width; ++u) {
    const std::uint64_t r = mix64(row.first_key + u * kNoiseGolden);
    const auto a = static_cast<std::uint32_t>(r & kTableMask);
    const auto b = static_cast<std::uint32_t>((r >> kNoiseTableBits) & kTableMask);
    const auto drop = static_cast<std::uint32_t>((r >> 24) & 0xFFFFFF);
    float z = z_m[u];
    const float g = table[a] + table[b];
    z += row.sigma_per_m2 * z * z * g;
    const bool ok = (drop >= row.drop_threshold) & (z >= row.min_range_m) & (z <= row.max_range_m);
    const float q = std::min(65535.0f, z * row.inv_scale + 0.5f);
    out[u] = static_cast<std::uint16_t>(static_cast<std::int32_t>(ok ? q : 0.0f));
  }
}

}  // namespace

std::vector<float> make_gaussian_table() {
  // Each draw is (T[a] + T[b]) of two independent entries: the sum of two normals is normal, with
  // 2^24 values and tails to 4.9 sigma instead of one entry's 3.5.
  std::vector<float> table(kNoiseTableSize);
  double sum2 = 0.0;
  for (std::size_t k = 0; k < kNoiseTableSize; ++k) {
    const double g =
        normal_quantile((static_cast<double>(k) + 0.5) / static_cast<double>(kNoiseTableSize));
    table[k] = static_cast<float>(g);
    sum2 += g * g;
  }
  const double to_unit = 1.0 / std::sqrt(2.0 * sum2 / static_cast<double>(kNoiseTableSize));
  for (float& g : table) g = static_cast<float>(static_cast<double>(g) * to_unit);
  return table;
}

void noisy_row_portable(const NoiseRow& row, const float* z_m, std::uint16_t* out,
                        std::size_t width) {
  row_loop(row, z_m, out, width);
}

#if defined(__x86_64__) && defined(__GNUC__)
// AVX2 only (no FMA): GCC vectorises the 64-bit hash and the table look-ups (gathers).
__attribute__((target("avx2"))) void noisy_row_avx2(const NoiseRow& row, const float* z_m,
                                                    std::uint16_t* out, std::size_t width) {
  row_loop(row, z_m, out, width);
}
// AVX-512 F/DQ/VL/BW, no FMA either (GCC's avx512f does not imply it): vpmullq for the hash.
__attribute__((target("avx512f,avx512dq,avx512vl,avx512bw"))) void noisy_row_avx512(
    const NoiseRow& row, const float* z_m, std::uint16_t* out, std::size_t width) {
  row_loop(row, z_m, out, width);
}
#else
void noisy_row_avx2(const NoiseRow& row, const float* z_m, std::uint16_t* out, std::size_t width) {
  row_loop(row, z_m, out, width);
}
void noisy_row_avx512(const NoiseRow& row, const float* z_m, std::uint16_t* out,
                      std::size_t width) {
  row_loop(row, z_m, out, width);
}
#endif

void noisy_row(const NoiseRow& row, const float* z_m, std::uint16_t* out, std::size_t width) {
  if (avx512_available()) {
    noisy_row_avx512(row, z_m, out, width);
  } else if (avx2_available()) {
    noisy_row_avx2(row, z_m, out, width);
  } else {
    noisy_row_portable(row, z_m, out, width);
  }
}

}  // namespace rb5::sim

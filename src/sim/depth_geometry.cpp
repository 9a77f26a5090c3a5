#include "sim/depth_geometry.hpp"

#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace rb5::sim {

namespace {

constexpr float kNoHit = std::numeric_limits<float>::max();

}  // namespace

void true_depth_row_portable(const GeometryRow& row, float* z_m, std::size_t width) {
  const float zc = row.camera_z_m;
  for (std::size_t u = 0; u < width; ++u) {
    const DepthBinCast& bin = row.bins[row.pixel_bin[u]];
    const float s = row.pixel_slope[u];
    // Computed, not tabled: two more 4-byte tables would add 40 % to the 10 bytes per pixel
    // that stream from memory every frame.
    const float r_floor = s < 0.0f ? zc / -s : kNoHit;
    const DepthRun* runs = &row.runs[bin.first];
    float hit = kNoHit;
    for (std::size_t k = 0; k < bin.count; ++k) {
      const DepthRun& run = runs[k];
      if (r_floor <= run.r_in_m) break;
      if (zc + s * run.r_in_m <= run.height_m) {
        hit = run.r_in_m;
        break;
      }
      if (s < 0.0f) {
        const float r_top = (run.height_m - zc) / s;
        if (r_top < run.r_out_m) {
          hit = r_top;
          break;
        }
      }
    }
    if (hit == kNoHit && r_floor <= bin.cast_range_m) hit = r_floor;
    // Beyond the sensor's reach there is no stereo match: invalid, whatever the noise would
    // say (a 24 m wall with sigma = 0.0075 z^2 = 4.3 m would otherwise, now and then, come back
    // as a phantom return a few decimetres in front of the camera).
    const bool ok = hit < kNoHit && hit * row.pixel_depth_per_m[u] <= row.max_range_m;
    z_m[u] = ok ? hit * row.pixel_depth_per_m[u] : 0.0f;
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// Sixteen pixels at a time; a lane leaves the walk over its runs where the portable loop breaks
// (its mask bit clears), and the walk ends when no lane is left. Separate multiply and add (this
// file is built with -ffp-contract=off: no FMA), the same divisions.
__attribute__((target("avx512f,avx512dq,avx512vl,avx512bw"))) void true_depth_row_avx512(
    const GeometryRow& row, float* z_m, std::size_t width) {
  const __m512 zc = _mm512_set1_ps(row.camera_z_m);
  const __m512 no_hit = _mm512_set1_ps(kNoHit);
  const __m512 max_range = _mm512_set1_ps(row.max_range_m);
  const __m512 zero = _mm512_setzero_ps();
  const __m512i three = _mm512_set1_epi32(3);
  const __m512i one = _mm512_set1_epi32(1);
  const __m512i zero_i = _mm512_setzero_si512();
  const char* bins = reinterpret_cast<const char*>(row.bins);
  const char* runs = reinterpret_cast<const char*>(row.runs);
  for (std::size_t u = 0; u < width; u += 16) {
    const std::size_t n = width - u < 16 ? width - u : 16;
    const auto lanes = static_cast<__mmask16>(n == 16 ? 0xFFFFu : (1u << n) - 1u);
    const __m512i bin =
        _mm512_maskz_cvtepu16_epi32(lanes, _mm256_maskz_loadu_epi16(lanes, row.pixel_bin + u));
    const __m512i bin3 = _mm512_mullo_epi32(bin, three);  // DepthBinCast: three 4-byte fields
    const __m512i first = _mm512_mask_i32gather_epi32(zero_i, lanes, bin3, bins, 4);
    __m512i left = _mm512_mask_i32gather_epi32(zero_i, lanes, bin3, bins + 4, 4);
    const __m512 cast_range = _mm512_mask_i32gather_ps(zero, lanes, bin3, bins + 8, 4);
    const __m512 s = _mm512_maskz_loadu_ps(lanes, row.pixel_slope + u);
    const __m512 depth_per_m = _mm512_maskz_loadu_ps(lanes, row.pixel_depth_per_m + u);
    const __mmask16 down = _mm512_mask_cmp_ps_mask(lanes, s, zero, _CMP_LT_OQ);
    // -s by its sign bit, as the scalar negation.
    const __m512 minus_s = _mm512_castsi512_ps(
        _mm512_xor_si512(_mm512_castps_si512(s), _mm512_set1_epi32(static_cast<int>(0x80000000u))));
    const __m512 r_floor = _mm512_mask_div_ps(no_hit, down, zc, minus_s);
    __m512 hit = no_hit;
    __m512i run3 = _mm512_mullo_epi32(first, three);  // DepthRun: three 4-byte fields
    __mmask16 walking = _mm512_mask_cmpgt_epi32_mask(lanes, left, zero_i);
    while (walking != 0) {
      const __m512 r_in = _mm512_mask_i32gather_ps(zero, walking, run3, runs, 4);
      const __m512 r_out = _mm512_mask_i32gather_ps(zero, walking, run3, runs + 4, 4);
      const __m512 height = _mm512_mask_i32gather_ps(zero, walking, run3, runs + 8, 4);
      const __mmask16 floor_first = _mm512_mask_cmp_ps_mask(walking, r_floor, r_in, _CMP_LE_OQ);
      const __mmask16 at_run = walking & static_cast<__mmask16>(~floor_first);
      const __m512 z_face = _mm512_add_ps(zc, _mm512_mul_ps(s, r_in));
      const __mmask16 face = _mm512_mask_cmp_ps_mask(at_run, z_face, height, _CMP_LE_OQ);
      hit = _mm512_mask_mov_ps(hit, face, r_in);
      const __mmask16 try_top = at_run & static_cast<__mmask16>(~face) & down;
      const __m512 r_top = _mm512_maskz_div_ps(try_top, _mm512_sub_ps(height, zc), s);
      const __mmask16 top = _mm512_mask_cmp_ps_mask(try_top, r_top, r_out, _CMP_LT_OQ);
      hit = _mm512_mask_mov_ps(hit, top, r_top);
      left = _mm512_sub_epi32(left, one);
      run3 = _mm512_add_epi32(run3, three);
      walking = _mm512_mask_cmpgt_epi32_mask(
          at_run & static_cast<__mmask16>(~face) & static_cast<__mmask16>(~top), left, zero_i);
    }
    const __mmask16 floor_hit = _mm512_mask_cmp_ps_mask(
        _mm512_mask_cmp_ps_mask(lanes, hit, no_hit, _CMP_EQ_OQ), r_floor, cast_range, _CMP_LE_OQ);
    hit = _mm512_mask_mov_ps(hit, floor_hit, r_floor);
    const __m512 z = _mm512_mul_ps(hit, depth_per_m);
    const __mmask16 ok = _mm512_mask_cmp_ps_mask(
        _mm512_cmp_ps_mask(hit, no_hit, _CMP_LT_OQ) & lanes, z, max_range, _CMP_LE_OQ);
    _mm512_mask_storeu_ps(z_m + u, lanes, _mm512_maskz_mov_ps(ok, z));
  }
}
#else
void true_depth_row_avx512(const GeometryRow& row, float* z_m, std::size_t width) {
  true_depth_row_portable(row, z_m, width);
}
#endif

void true_depth_row(const GeometryRow& row, float* z_m, std::size_t width) {
  // The portable build everywhere for now: on this project's AMD EPYC (Zen 4) the AVX-512 build's
  // gathers make a frame about 20 % slower (rb5_bench_sim BM_DepthCameraFrame, 1.32 vs 1.08 ms
  // CPU with noise), so it is kept only for the tests that hold it to the same depths.
  true_depth_row_portable(row, z_m, width);
}

}  // namespace rb5::sim

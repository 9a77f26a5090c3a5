// The simulated D435's depth noise, dropouts and quantisation for one image row (DepthCamera's
// second pass). The noise is counter-based: pixel i of frame f draws mix64(frame_key + i * golden),
// a pure function of (seed, frame, pixel), so no generator state orders the pixels.
//
// Three builds of the same row loop: a portable one, and on x86-64 one compiled for AVX2 (eight
// pixels at a time, the 64-bit hash included) and one for AVX-512, the widest the CPU has chosen
// at run time. All do the same IEEE operations lane by lane (no FMA contraction, no
// reassociation), so they give the same bytes; tests check that.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rb5::sim {

constexpr std::uint64_t kNoiseGolden = 0x9E3779B97F4A7C15ull;

/// splitmix64's finaliser (the noise's hash).
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// One row's constants. Each draw uses bits 0-23 of the hash for two entries of `gaussian_table`
/// (kNoiseTableBits each) and bits 24-47 for the dropout.
struct NoiseRow {
  const float* gaussian_table = nullptr;  ///< kNoiseTableSize normal quantiles, variance 1/2 each
  std::uint64_t first_key = 0;            ///< frame_key + (index of the row's first pixel) * golden
  float sigma_per_m2 = 0.0f;              ///< sigma(z) = sigma_per_m2 * z^2
  std::uint32_t drop_threshold = 0;       ///< dropout when bits 24-47 are below this (of 2^24)
  float min_range_m = 0.0f;               ///< depths outside [min, max] come out 0 (invalid)
  float max_range_m = 0.0f;
  float inv_scale = 1.0f;  ///< depth units per metre
};

constexpr unsigned kNoiseTableBits = 12;
constexpr std::size_t kNoiseTableSize = std::size_t{1} << kNoiseTableBits;

/// The normal quantile table (4096 entries, 16 KiB: it stays in the L1 cache), scaled so that the
/// sum of two entries has unit variance.
std::vector<float> make_gaussian_table();

/// z_m[u] (true depth, 0 = no return) -> out[u] with noise and dropouts, quantised; width pixels.
/// Picks the AVX-512 build when the CPU has it, else the AVX2 one, else the portable one.
void noisy_row(const NoiseRow& row, const float* z_m, std::uint16_t* out, std::size_t width);
/// The three builds, for the test that they agree (noisy_row_avx2 only where avx2_available(),
/// noisy_row_avx512 only where avx512_available(), sim/cpu_features.hpp). AVX-512 (with DQ) has
/// the 64-bit multiply the hash needs in one instruction, where AVX2 takes several.
void noisy_row_portable(const NoiseRow& row, const float* z_m, std::uint16_t* out,
                        std::size_t width);
void noisy_row_avx2(const NoiseRow& row, const float* z_m, std::uint16_t* out, std::size_t width);
void noisy_row_avx512(const NoiseRow& row, const float* z_m, std::uint16_t* out, std::size_t width);

}  // namespace rb5::sim

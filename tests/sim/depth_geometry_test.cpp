// The camera's geometry row: the AVX-512 build gives the same depths, bit for bit, as the
// portable one, on random casts and on the ties where a comparison's outcome flips (a pixel ray
// exactly at a face's top edge, at a run's far edge, the floor exactly at a run's start).
#include "sim/depth_geometry.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "sim/cpu_features.hpp"

namespace rb5::sim {
namespace {

constexpr float kCameraZ = 0.3f;
constexpr std::uint32_t kMaxRuns = 24;

struct Frame {
  std::vector<DepthBinCast> bins;
  std::vector<DepthRun> runs;
  std::vector<std::uint16_t> pixel_bin;
  std::vector<float> slope, depth_per_m;
};

// Random bins of 0-24 runs; pixels with random bins and slopes (up, level, down), some slopes
// and run edges chosen so that a test is an exact tie.
Frame random_frame(std::size_t width, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Frame f;
  const std::size_t bin_count = 40;
  for (std::size_t b = 0; b < bin_count; ++b) {
    const auto count = static_cast<std::uint32_t>(rng() % (kMaxRuns + 1));
    DepthBinCast cast{static_cast<std::uint32_t>(f.runs.size()), count, 0.0f};
    float r = 0.2f + unit(rng);
    for (std::uint32_t k = 0; k < count; ++k) {
      const float len = 0.05f + unit(rng);
      const float height = (rng() % 4 == 0) ? 2.5f : 0.02f + 0.6f * unit(rng);
      f.runs.push_back({r, k + 1 == count && rng() % 3 == 0 ? 3.4e38f : r + len, height});
      r += len + (rng() % 2 == 0 ? 0.0f : unit(rng));
    }
    cast.cast_range_m = rng() % 5 == 0 ? 10.0f : r * unit(rng) * 1.5f;
    f.bins.push_back(cast);
  }
  for (std::size_t u = 0; u < width; ++u) {
    const auto b = static_cast<std::uint16_t>(rng() % bin_count);
    f.pixel_bin.push_back(b);
    float s = -0.6f + 1.2f * unit(rng);
    const DepthBinCast& cast = f.bins[b];
    if (cast.count > 0) {
      const DepthRun& run = f.runs[cast.first + rng() % cast.count];
      switch (rng() % 6) {
        case 0:  // the ray passes the face's top edge exactly: zc + s r_in == height
          s = (run.height_m - kCameraZ) / run.r_in_m;
          break;
        case 1:  // the floor exactly at the run's start: zc / -s == r_in
          s = -kCameraZ / run.r_in_m;
          break;
        case 2:  // level
          s = 0.0f;
          break;
        case 3:
          s = -0.0f;
          break;
        default:
          break;
      }
    }
    f.slope.push_back(s);
    f.depth_per_m.push_back(0.8f + 0.4f * unit(rng));
  }
  // Runs whose far edge lies exactly where some pixel's ray meets their top.
  for (std::size_t u = 0; u < width; u += 7) {
    const DepthBinCast& cast = f.bins[f.pixel_bin[u]];
    if (cast.count == 0 || !(f.slope[u] < 0.0f)) continue;
    DepthRun& run = f.runs[cast.first + (u / 7) % cast.count];
    const float r_top = (run.height_m - kCameraZ) / f.slope[u];
    if (r_top > run.r_in_m) run.r_out_m = r_top;
  }
  return f;
}

GeometryRow row_of(const Frame& f, float max_range_m) {
  GeometryRow row;
  row.pixel_bin = f.pixel_bin.data();
  row.pixel_slope = f.slope.data();
  row.pixel_depth_per_m = f.depth_per_m.data();
  row.bins = f.bins.data();
  row.runs = f.runs.data();
  row.camera_z_m = kCameraZ;
  row.max_range_m = max_range_m;
  return row;
}

TEST(DepthGeometry, TheAvx512BuildGivesTheSameDepthsAsThePortableOne) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  std::size_t hits = 0, floors = 0, none = 0;
  for (const std::size_t width : {std::size_t{1}, std::size_t{13}, std::size_t{16}, std::size_t{17},
                                  std::size_t{640}, std::size_t{3001}}) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
      const Frame f = random_frame(width, seed);
      for (const float max_range : {10.0f, 1.5f}) {
        const GeometryRow row = row_of(f, max_range);
        std::vector<float> plain(width, -1.0f), wide(width, -2.0f);
        true_depth_row_portable(row, plain.data(), width);
        true_depth_row_avx512(row, wide.data(), width);
        for (std::size_t u = 0; u < width; ++u) {
          ASSERT_EQ(std::bit_cast<std::uint32_t>(wide[u]), std::bit_cast<std::uint32_t>(plain[u]))
              << "width " << width << ", seed " << seed << ", pixel " << u << ": " << wide[u]
              << " vs " << plain[u];
          if (plain[u] == 0.0f) {
            ++none;
          } else if (f.slope[u] < 0.0f && plain[u] == (kCameraZ / -f.slope[u]) * f.depth_per_m[u]) {
            ++floors;
          } else {
            ++hits;
          }
        }
      }
    }
  }
  // Every outcome occurs (the comparison covers them all).
  EXPECT_GT(hits, 1000u);
  EXPECT_GT(floors, 1000u);
  EXPECT_GT(none, 1000u);
}

// The portable build is the rule as DepthCamera applied it: a hand-made bin, pixel by pixel.
TEST(DepthGeometry, ThePortableRowFollowsTheRule) {
  Frame f;
  // One bin: a 0.1 m step from 1 to 2 m, then a 2.5 m wall at 3 m; cast to 3 m.
  f.runs = {{1.0f, 2.0f, 0.1f}, {3.0f, 3.4e38f, 2.5f}};
  f.bins = {{0, 2, 3.0f}};
  const std::vector<float> slopes = {
      0.5f,    // up: over the step, into the wall's face at 3 m
      -0.15f,  // down: the floor at 2 m... the step's top at (0.1 - 0.3) / -0.15 = 1.33 m first
      -0.5f,   // steeply down: the floor at 0.6 m, before the step
      -0.25f,  // the step's face at 1 m: 0.3 - 0.25 = 0.05 <= 0.1
  };
  for (const float s : slopes) {
    f.pixel_bin.push_back(0);
    f.slope.push_back(s);
    f.depth_per_m.push_back(1.0f);
  }
  std::vector<float> z(slopes.size());
  true_depth_row_portable(row_of(f, 10.0f), z.data(), z.size());
  EXPECT_FLOAT_EQ(z[0], 3.0f);
  EXPECT_FLOAT_EQ(z[1], (0.1f - kCameraZ) / -0.15f);
  EXPECT_FLOAT_EQ(z[2], kCameraZ / 0.5f);
  EXPECT_FLOAT_EQ(z[3], 1.0f);
  // Beyond the maximum range: no return.
  true_depth_row_portable(row_of(f, 2.0f), z.data(), z.size());
  EXPECT_EQ(z[0], 0.0f);
  EXPECT_FLOAT_EQ(z[3], 1.0f);
}

}  // namespace
}  // namespace rb5::sim

// Simulated D435 frames per second at 640 x 480 on one core (target >= 200), and the heap
// allocations per frame in steady state (target 0), in the hallway-loop world; the coverage
// truth's update per frame.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "common/allocation_counter.hpp"
#include "common/robot_config.hpp"
#include "sim/collision_map.hpp"
#include "sim/coverage_tracker.hpp"
#include "sim/cpu_features.hpp"
#include "sim/depth_camera.hpp"
#include "sim/depth_noise.hpp"
#include "sim/reachable_space.hpp"
#include "sim/world_loader.hpp"

namespace {

using rb5::Pose2;

const rb5::sim::World& hallway() {
  static const rb5::sim::World world =
      rb5::sim::load_world(std::string(RB5_SOURCE_DIR) + "/worlds/hallway-loop.yaml");
  return world;
}

// Poses along the left corridor and round the first corner (walls near and far).
Pose2 pose_at(long k) {
  const double s = static_cast<double>(k % 200) * 0.1;  // 0..20 m
  if (s < 13.0) return {1.1, 3.0 + s, 1.5708};
  return {1.1 + (s - 13.0), 17.1, 0.0};
}

void BM_DepthCameraFrame(benchmark::State& state) {
  const rb5::sim::World& world = hallway();
  rb5::sim::DepthCamera camera(rb5::CameraConfig{}, rb5::sim::DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(state.range(0) != 0);
  camera.render(world.grid, pose_at(0));  // warm up
  long k = 0;
  const long before = rb5::allocation_count();
  for (auto _ : state) {
    const rb5::DepthImageView view = camera.render(world.grid, pose_at(k++));
    benchmark::DoNotOptimize(view.data);
  }
  const long allocations = rb5::allocation_count() - before;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["allocs_per_frame"] =
      static_cast<double>(allocations) / static_cast<double>(state.iterations());
}
// First arg 1: with depth noise and dropouts (as the simulator runs); 0: without (what the noise
// costs).
BENCHMARK(BM_DepthCameraFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// The coverage truth's update for one frame (CoverageTracker::observe, once per planning step),
// from 20 cameras rendered along the same route (the tracker reads the last render's pose and
// per-bin block ranges). After the first round every cell is seen: the steady state's work.
void BM_CoverageObserve(benchmark::State& state) {
  const rb5::sim::World& world = hallway();
  const rb5::RobotConfig robot;
  const rb5::CameraConfig camera_config;
  const double range_m = 3.0;  // PerceptionConfig's range_limit_m, as the simulator uses it
  const rb5::sim::CollisionMap collision(world.grid, robot);
  const rb5::sim::ReachableSpace reachable =
      rb5::sim::compute_reachable_space(collision, world.start_map.position(), world.boundary_map,
                                        rb5::sim::camera_view_limits(camera_config, range_m));
  rb5::sim::CoverageTracker tracker(world, reachable, range_m,
                                    rb5::sim::floor_blind_distance_m(camera_config));
  std::vector<rb5::sim::DepthCamera> cameras;
  for (long k = 0; k < 20; ++k) {
    cameras.emplace_back(camera_config, rb5::sim::DepthNoiseConfig{}, 1);
    cameras.back().set_blocking_height(robot.clearance_m);
    cameras.back().render(world.grid, pose_at(k * 10));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.observe(cameras[k++ % cameras.size()]).size());
  }
  state.counters["coverage"] = tracker.coverage();
}
BENCHMARK(BM_CoverageObserve)->Unit(benchmark::kMicrosecond);

// The camera's noise pass over one 640-pixel row: the portable build (Arg 0), the AVX2 one
// (Arg 1) and the AVX-512 one (Arg 2), each where the CPU has it.
void BM_NoiseRow(benchmark::State& state) {
  if (state.range(0) == 1 && !rb5::sim::avx2_available()) {
    state.SkipWithError("no AVX2 on this CPU");
    return;
  }
  if (state.range(0) == 2 && !rb5::sim::avx512_available()) {
    state.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  const std::vector<float> table = rb5::sim::make_gaussian_table();
  std::vector<float> z(640);
  for (std::size_t u = 0; u < z.size(); ++u) z[u] = 0.5f + 0.01f * static_cast<float>(u);
  std::vector<std::uint16_t> out(z.size());
  rb5::sim::NoiseRow row;
  row.gaussian_table = table.data();
  row.sigma_per_m2 = 0.0075f;
  row.drop_threshold = 335544;
  row.min_range_m = 0.3f;
  row.max_range_m = 10.0f;
  row.inv_scale = 1000.0f;
  for (auto _ : state) {
    row.first_key += 640 * rb5::sim::kNoiseGolden;
    if (state.range(0) == 2) {
      rb5::sim::noisy_row_avx512(row, z.data(), out.data(), z.size());
    } else if (state.range(0) == 1) {
      rb5::sim::noisy_row_avx2(row, z.data(), out.data(), z.size());
    } else {
      rb5::sim::noisy_row_portable(row, z.data(), out.data(), z.size());
    }
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_NoiseRow)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// A single read pass over a 640 x 480 uint16 image, for scale.
void BM_ReadPass(benchmark::State& state) {
  rb5::sim::DepthCamera camera(rb5::CameraConfig{}, rb5::sim::DepthNoiseConfig{}, 1);
  camera.render(hallway().grid, pose_at(0));
  const auto& buffer = camera.buffer();
  for (auto _ : state) {
    unsigned long sum = 0;
    for (std::uint16_t v : buffer) sum += v;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_ReadPass)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

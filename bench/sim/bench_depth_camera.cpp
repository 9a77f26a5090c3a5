// Simulated D435 frames per second at 640 x 480 on one core (target >= 200), and the heap
// allocations per frame in steady state (target 0), in the hallway-loop world.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <new>

#include "common/allocation_counter.hpp"
#include "sim/depth_camera.hpp"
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
// Arg 1: with depth noise and dropouts (as the simulator runs); 0: without (what the noise costs).
BENCHMARK(BM_DepthCameraFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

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

// rb5_bench_core: the exploration core's speed on a synthetic 640 x 480 D435 corridor frame
// (walls 2 m apart, floor, a box on the right), with references measured in the same run:
//  - ReadPass/Depth, ReadPass/Cloud: one pass reading every pixel / point (the floor of any
//    per-frame algorithm: memory bandwidth);
//  - Perception/Depth, Perception/Cloud: stage 1 on the same data;
//  - Explorer/PlanningStep: one full Explorer::update() (perception + planning + coverage);
//  - Pcl/VoxelGrid5cm+EuclideanCluster10cm: when PCL is installed.
// Every benchmark reports allocs_per_frame (global operator new is replaced with a counter).
// At the end the ratios to the read pass are printed (targets: perception within 5x of the read
// pass, >= 50x faster than the PCL pipeline, 0 allocations per frame).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <new>
#include <set>
#include <string>
#include <vector>

#include "common/allocation_counter.hpp"
#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "perception/depth_to_cloud.hpp"
#include "perception/perception.hpp"
#include "perception/synthetic_scene.hpp"
#ifdef RB5_HAVE_PCL
#include "pcl_reference.hpp"
#endif

namespace rb5 {
namespace {

// ---- the frame ---------------------------------------------------------------------------------
struct CorridorFrame {
  CameraConfig camera;  // D435 defaults: 640 x 480, 0.45 m high, 13 deg down
  std::vector<std::uint16_t> depth;
  std::vector<float> xyz;  // the same frame deprojected (optical frame, NaN = invalid)
  DepthImageView depth_view;
  PointCloudView cloud_view;
};

CorridorFrame make_corridor_frame(bool with_box) {
  CorridorFrame f;
  SyntheticScene scene = SyntheticScene::corridor(1.0, 30.0, 2.5);
  if (with_box) scene.boxes.push_back({Vec3(2.0, -0.6, 0.0), Vec3(2.3, -0.2, 0.5)});
  render_depth(scene, f.camera, f.depth, 0.01, 11);  // 1 % depth noise
  f.depth_view = depth_view(f.depth, f.camera);
  f.cloud_view = depth_to_cloud(f.depth_view, f.xyz);
  return f;
}

/// The corridor with a box on the right, 2 m ahead.
const CorridorFrame& corridor_frame() {
  static const CorridorFrame frame = make_corridor_frame(true);
  return frame;
}

/// The plain corridor: the same view from anywhere along it (for steps with a moving robot).
const CorridorFrame& plain_corridor_frame() {
  static const CorridorFrame frame = make_corridor_frame(false);
  return frame;
}

// Counts allocations over the timed loop and reports them per frame.
class AllocationCount {
 public:
  AllocationCount() : start_(rb5::allocation_count()) {}
  /// `excluded`: allocations of set-up work done inside the loop with the timing paused.
  void report(benchmark::State& state, std::int64_t excluded = 0) const {
    const double n = static_cast<double>(rb5::allocation_count() - start_ - excluded);
    state.counters["allocs_per_frame"] =
        state.iterations() > 0 ? n / static_cast<double>(state.iterations()) : 0.0;
  }

 private:
  std::int64_t start_;
};

// ---- benchmarks --------------------------------------------------------------------------------
void ReadPassDepth(benchmark::State& state) {
  const CorridorFrame& f = corridor_frame();
  const AllocationCount allocations;
  for (auto _ : state) {
    std::uint64_t sum = 0, valid = 0;
    for (const std::uint16_t d : f.depth) {
      sum += d;
      valid += d != 0;
    }
    benchmark::DoNotOptimize(sum);
    benchmark::DoNotOptimize(valid);
  }
  allocations.report(state);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(f.depth.size() * 2));
}

void ReadPassCloud(benchmark::State& state) {
  const CorridorFrame& f = corridor_frame();
  const AllocationCount allocations;
  for (auto _ : state) {
    float sum = 0.0F;
    std::uint64_t valid = 0;
    for (std::size_t i = 0; i < f.cloud_view.point_count; ++i) {
      const float* p = f.cloud_view.data + 3 * i;
      const float s = p[0] + p[1] + p[2];
      const bool ok = s == s;  // NaN check, branch-free
      sum += ok ? s : 0.0F;
      valid += ok;
    }
    benchmark::DoNotOptimize(sum);
    benchmark::DoNotOptimize(valid);
  }
  allocations.report(state);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(f.xyz.size() * 4));
}

void PerceptionDepth(benchmark::State& state) {
  const CorridorFrame& f = corridor_frame();
  Perception perception(PerceptionConfig{}, f.camera, RobotConfig{});
  perception.update(f.depth_view);  // first frame outside the count (none expected either)
  const AllocationCount allocations;
  for (auto _ : state) benchmark::DoNotOptimize(perception.update(f.depth_view).points.data());
  allocations.report(state);
  state.counters["obstacles"] = static_cast<double>(perception.scan().obstacles.size());
  state.counters["valid_points"] = static_cast<double>(perception.scan().valid_points);
}

void PerceptionCloud(benchmark::State& state) {
  const CorridorFrame& f = corridor_frame();
  Perception perception(PerceptionConfig{}, f.camera, RobotConfig{});
  perception.update(f.cloud_view);
  const AllocationCount allocations;
  for (auto _ : state) benchmark::DoNotOptimize(perception.update(f.cloud_view).points.data());
  allocations.report(state);
  state.counters["obstacles"] = static_cast<double>(perception.scan().obstacles.size());
  state.counters["valid_points"] = static_cast<double>(perception.scan().valid_points);
}

// One Explorer::update() per iteration while the robot advances 5 cm per step down the plain
// corridor (which looks the same from anywhere along it), so that every step plans; every 200
// steps the explorer restarts (outside the timing and the allocation count).
void ExplorerPlanningStep(benchmark::State& state) {
  const CorridorFrame& f = plain_corridor_frame();
  Config config;
  config.camera = f.camera;
  auto explorer = std::make_unique<Explorer>(config);
  double time_s = 0.0;
  Pose2 pose_map{0.0, 0.0, 0.0};
  explorer->update(f.depth_view, pose_map, time_s);
  std::int64_t excluded = 0;
  std::int64_t steps = 0, new_phis = 0;
  const AllocationCount allocations;
  for (auto _ : state) {
    if (++steps % 200 == 0) {
      state.PauseTiming();
      const std::int64_t before = rb5::allocation_count();
      explorer = std::make_unique<Explorer>(config);
      pose_map = Pose2{0.0, 0.0, 0.0};
      explorer->update(f.depth_view, pose_map, time_s += 0.2);
      excluded += rb5::allocation_count() - before;
      state.ResumeTiming();
    }
    pose_map.x_m += 0.05;
    time_s += 0.2;
    new_phis += explorer->update(f.depth_view, pose_map, time_s).new_phi ? 1 : 0;
  }
  allocations.report(state, excluded);
  state.counters["new_phi_fraction"] =
      static_cast<double>(new_phis) / static_cast<double>(std::max<std::int64_t>(1, steps));
  state.SetLabel(std::string("last state: ") + to_string(explorer->output().state));
}

#ifdef RB5_HAVE_PCL
void PclVoxelCluster(benchmark::State& state) {
  const CorridorFrame& f = corridor_frame();
  bench::PclReference pcl(f.cloud_view);
  const AllocationCount allocations;
  std::size_t clusters = 0;
  for (auto _ : state) benchmark::DoNotOptimize(clusters = pcl.run());
  allocations.report(state);
  state.counters["clusters"] = static_cast<double>(clusters);
}
#endif

// ---- ratios ------------------------------------------------------------------------------------
// Prints the usual console table and keeps each benchmark's real and CPU time per iteration
// [ns] (the median over repetitions, if any).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      // One repetition: its time; with --benchmark_repetitions: the median.
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type != Run::RT_Iteration && !median) continue;
      if (!median && have_median_.count(run.run_name.str()) != 0) continue;
      if (median) have_median_.insert(run.run_name.str());
      const double to_ns = 1e9 / benchmark::GetTimeUnitMultiplier(run.time_unit);
      real_ns_[run.run_name.str()] = run.GetAdjustedRealTime() * to_ns;
      cpu_ns_[run.run_name.str()] = run.GetAdjustedCPUTime() * to_ns;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    std::printf("\nRatios per frame, real time [CPU time]:\n");
    ratio("Perception/Depth", "ReadPass/Depth", "target <= 5");
    ratio("Perception/Cloud", "ReadPass/Cloud", "target <= 5");
    ratio("Perception/Depth", "ReadPass/Cloud", "vs reading the xyz cloud once");
    ratio("Pcl/VoxelGrid5cm+EuclideanCluster10cm", "Perception/Depth", "target >= 50");
    ratio("Pcl/VoxelGrid5cm+EuclideanCluster10cm", "Perception/Cloud", "target >= 50");
    ratio("Explorer/PlanningStep", "Perception/Depth", "planning step / its perception");
  }

 private:
  void ratio(const std::string& a, const std::string& b, const char* note) const {
    const auto ia = real_ns_.find(a), ib = real_ns_.find(b);
    if (ia == real_ns_.end() || ib == real_ns_.end()) return;
    std::printf("  %-40s / %-18s = %8.2f [%8.2f]  (%s)\n", a.c_str(), b.c_str(),
                ia->second / ib->second, cpu_ns_.at(a) / cpu_ns_.at(b), note);
  }
  std::map<std::string, double> real_ns_, cpu_ns_;
  std::set<std::string> have_median_;
};

}  // namespace
}  // namespace rb5

BENCHMARK(rb5::ReadPassDepth)->Name("ReadPass/Depth")->Unit(benchmark::kMicrosecond);
BENCHMARK(rb5::ReadPassCloud)->Name("ReadPass/Cloud")->Unit(benchmark::kMicrosecond);
BENCHMARK(rb5::PerceptionDepth)->Name("Perception/Depth")->Unit(benchmark::kMicrosecond);
BENCHMARK(rb5::PerceptionCloud)->Name("Perception/Cloud")->Unit(benchmark::kMicrosecond);
BENCHMARK(rb5::ExplorerPlanningStep)->Name("Explorer/PlanningStep")->Unit(benchmark::kMicrosecond);
#ifdef RB5_HAVE_PCL
BENCHMARK(rb5::PclVoxelCluster)
    ->Name("Pcl/VoxelGrid5cm+EuclideanCluster10cm")
    ->Unit(benchmark::kMillisecond);
#endif

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rb5::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}

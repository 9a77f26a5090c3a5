// rb5_bench_global: the global layer's per-frame cost on the largest map of the shared data
// (mine_bruceton: 3350 m^2 of tunnels, 120 m x 120 m; RB5_BENCH_MAP=path/map.yaml for another).
//
// The explored grid (the explorer's: 0.1 m cells, 200 m square) is revealed frame by frame along
// a depth-first tour of the map's free space at 1 m steps, each frame marking what a 360-degree,
// 5 m sensor sees from there with line of sight (free cells free, wall cells occupied): the
// change log a frame gives the global layer, the whole map seen at the end. Measured per frame:
//  - Global/Upkeep: FrontierMap + ClearanceMap update from the frame's change log;
//  - Global/Choice: the target choice and path from the tour's position on the grid so far;
//  - Global/UpkeepAndChoice: both (what a planning step that re-chooses costs);
//  - Global/RebuildFullMap: a loop closure's rebuild on the fully seen map;
//  - Global/ChoiceNearlyFullMap: a choice from the tour's start with only its last frames'
//    area unseen (the search crosses the whole map: the worst case).
// Each per-frame benchmark reports max_cpu_ms (the slowest frame after the first, in this
// thread's CPU time: the machine is shared, wall time is not the code's), first_cpu_ms (the
// first frame sizes the per-cell arrays of the 200 m grid), frames, and allocs_per_frame (global
// operator new counted).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/allocation_counter.hpp"
#include "global/global_layer.hpp"
#include "sim/map_image.hpp"
#include "sim/map_server_map.hpp"

namespace rb5 {
namespace {

struct CellChange {
  GridIndex cell;
  CellState state;
};

struct Tour {
  std::string map;
  Vec2 grid_centre_map = Vec2::Zero();
  std::vector<Vec2> positions_map;              ///< one per frame
  std::vector<std::vector<CellChange>> frames;  ///< what each frame newly sees
  std::size_t cells_seen = 0;
};

constexpr double kGridCell = 0.1, kGridSize = 200.0, kRange = 5.0, kStep = 1.0;

// The map's occupancy at a map point: -1 unknown / outside, 0 free, 100 occupied.
struct TruthMap {
  sim::OccupancyGrid grid;
  int at(const Vec2& p) const {
    const Vec2 q = (p - grid.origin_map) / grid.resolution_m;
    const int ix = static_cast<int>(std::floor(q.x())), iy = static_cast<int>(std::floor(q.y()));
    if (ix < 0 || iy < 0 || ix >= grid.width || iy >= grid.height) return -1;
    // map_server data: image order, row 0 at the top.
    return grid.data[static_cast<std::size_t>(grid.height - 1 - iy) *
                         static_cast<std::size_t>(grid.width) +
                     static_cast<std::size_t>(ix)];
  }
  bool free_at(const Vec2& p) const {
    const int v = at(p);
    return v >= 0 && v < 50;
  }
};

TruthMap load_truth(const std::string& yaml) {
  const sim::MapServerMetadata meta = sim::read_map_server_yaml(yaml);
  return TruthMap{
      sim::axis_aligned(sim::occupancy_from_image(sim::read_map_image(meta.image_path), meta))};
}

// Marks what a 360-degree sensor of kRange sees from `p` into `seen` (a scratch grid) and
// records every cell whose state changes.
void look(const TruthMap& truth, ExploredGrid& seen, const Vec2& p, std::vector<CellChange>& out) {
  const int rays = 720;
  for (int r = 0; r < rays; ++r) {
    const double a = 2.0 * M_PI * r / rays;
    const Vec2 dir(std::cos(a), std::sin(a));
    for (double t = 0.0; t <= kRange; t += 0.5 * kGridCell) {
      const Vec2 q = p + t * dir;
      const auto i = seen.index_of(q);
      if (!i) break;
      const int v = truth.at(q);
      if (v < 0) break;  // unknown in the map: nothing seen beyond
      const CellState s = v >= 50 ? CellState::kOccupied : CellState::kFree;
      if (seen.at(*i) != s && seen.at(*i) != CellState::kOccupied) {
        seen.set_cell(*i, s);
        out.push_back({*i, s});
      }
      if (s == CellState::kOccupied) break;
    }
  }
}

bool straight_free(const TruthMap& truth, const Vec2& a, const Vec2& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.05));
  for (int k = 0; k <= n; ++k) {
    if (!truth.free_at(a + (b - a) * (static_cast<double>(k) / std::max(1, n)))) return false;
  }
  return true;
}

// Depth-first over a 1 m lattice of free points from the first free point (a tour that goes
// down each tunnel and comes back, as an explorer does).
Tour make_tour(const std::string& yaml) {
  Tour tour;
  tour.map = yaml;
  const TruthMap truth = load_truth(yaml);
  const double w = truth.grid.width * truth.grid.resolution_m;
  const double h = truth.grid.height * truth.grid.resolution_m;
  tour.grid_centre_map = truth.grid.origin_map + 0.5 * Vec2(w, h);
  ExploredGrid seen(tour.grid_centre_map, kGridSize, kGridCell);
  const int nx = static_cast<int>(w / kStep), ny = static_cast<int>(h / kStep);
  const auto lattice = [&](int ix, int iy) -> Vec2 {
    return truth.grid.origin_map + kStep * Vec2(ix + 0.5, iy + 0.5);
  };
  std::vector<std::uint8_t> visited(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  std::vector<std::pair<int, int>> stack;
  for (int iy = 0; iy < ny && stack.empty(); ++iy) {
    for (int ix = 0; ix < nx && stack.empty(); ++ix) {
      if (truth.free_at(lattice(ix, iy))) stack.emplace_back(ix, iy);
    }
  }
  while (!stack.empty()) {
    const auto [ix, iy] = stack.back();
    stack.pop_back();
    std::uint8_t& v = visited[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) +
                              static_cast<std::size_t>(ix)];
    if (v != 0) continue;
    v = 1;
    const Vec2 p = lattice(ix, iy);
    tour.positions_map.push_back(p);
    tour.frames.emplace_back();
    look(truth, seen, p, tour.frames.back());
    constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int jx = ix + kDx[d], jy = iy + kDy[d];
      if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
      if (visited[static_cast<std::size_t>(jy) * static_cast<std::size_t>(nx) +
                  static_cast<std::size_t>(jx)] != 0) {
        continue;
      }
      if (straight_free(truth, p, lattice(jx, jy))) stack.emplace_back(jx, jy);
    }
  }
  tour.cells_seen = seen.free_cells();
  return tour;
}

const Tour& tour() {
  static const Tour t = [] {
    const char* env = std::getenv("RB5_BENCH_MAP");
    const std::string yaml =
        env != nullptr ? env : std::string(RB5_SHARED_DATA_DIR) + "/maps/mine_bruceton/map.yaml";
    Tour made = make_tour(yaml);
    std::printf("tour of %s: %zu frames, %zu free cells seen\n", yaml.c_str(), made.frames.size(),
                made.cells_seen);
    return made;
  }();
  return t;
}

struct Replay {
  ExploredGrid grid{tour().grid_centre_map, kGridSize, kGridCell};
  GlobalLayer layer{GlobalConfig{}, RobotBody{}};
  std::size_t next = 0;
  void apply(std::size_t frame) {
    for (const CellChange& c : tour().frames[frame]) grid.set_cell(c.cell, c.state);
  }
};

enum class Measure { kUpkeep, kChoice, kBoth };

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// One benchmark iteration = one frame of the tour; past the last frame the replay starts over
// (outside the timing and the allocation count).
void run_frames(benchmark::State& state, Measure measure) {
  const Tour& t = tour();
  auto replay = std::make_unique<Replay>();
  double max_ms = 0.0, first_ms = 0.0;
  std::int64_t excluded = 0, frames = 0;
  const std::int64_t start_allocs = rb5::allocation_count();
  for (auto _ : state) {
    state.PauseTiming();
    const std::int64_t before = rb5::allocation_count();
    if (replay->next == t.frames.size()) replay = std::make_unique<Replay>();
    replay->apply(replay->next);
    if (measure == Measure::kChoice) {
      replay->layer.update(replay->grid);  // upkeep not measured here
      replay->grid.clear_changed();
    }
    excluded += rb5::allocation_count() - before;
    const Vec2 robot = t.positions_map[replay->next];
    ++replay->next;
    state.ResumeTiming();
    const double t0 = thread_cpu_ms();
    if (measure != Measure::kChoice) {
      replay->layer.update(replay->grid);
      replay->grid.clear_changed();
    }
    if (measure != Measure::kUpkeep) {
      const TargetChoice& c = replay->layer.choose(replay->grid, robot, 0.5 * replay->next, 0);
      benchmark::DoNotOptimize(c.kind);
    }
    const double ms = thread_cpu_ms() - t0;
    if (frames == 0) {
      first_ms = ms;
    } else {
      max_ms = std::max(max_ms, ms);
    }
    ++frames;
  }
  const double n = static_cast<double>(std::max<std::int64_t>(1, frames));
  state.counters["max_cpu_ms"] = max_ms;
  state.counters["first_cpu_ms"] = first_ms;
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["allocs_per_frame"] =
      static_cast<double>(rb5::allocation_count() - start_allocs - excluded) / n;
}

void GlobalUpkeep(benchmark::State& state) {
  run_frames(state, Measure::kUpkeep);
}
void GlobalChoice(benchmark::State& state) {
  run_frames(state, Measure::kChoice);
}
void GlobalUpkeepAndChoice(benchmark::State& state) {
  run_frames(state, Measure::kBoth);
}

// The tour applied but for its last `left_out` frames: the (nearly) fully seen map.
std::unique_ptr<Replay> full_map(std::size_t left_out = 0) {
  auto replay = std::make_unique<Replay>();
  for (std::size_t f = 0; f + left_out < tour().frames.size(); ++f) replay->apply(f);
  replay->layer.update(replay->grid);
  replay->grid.clear_changed();
  return replay;
}

void GlobalRebuildFullMap(benchmark::State& state) {
  auto replay = full_map(300);
  for (auto _ : state) {
    replay->layer.on_pose_correction(Pose2{});
    replay->layer.update(replay->grid);
  }
  state.counters["frontier_cells"] = static_cast<double>(replay->layer.frontier().frontier_cells());
}

void GlobalChoiceNearlyFullMap(benchmark::State& state) {
  // The last frames' area unseen: a frontier at the tour's far end, chosen from its start (the
  // search settles most of the map before it can stop).
  auto replay = full_map(300);
  const Vec2 start = tour().positions_map.front();
  std::size_t settled = 0;
  for (auto _ : state) {
    const TargetChoice& c = replay->layer.choose(replay->grid, start, 0.0, 0);
    settled = c.settled_cells;
    benchmark::DoNotOptimize(c.kind);
  }
  state.counters["settled_cells"] = static_cast<double>(settled);
  state.counters["free_cells"] = static_cast<double>(replay->grid.free_cells());
}

BENCHMARK(GlobalUpkeep)->Unit(benchmark::kMillisecond)->Iterations(2000);
BENCHMARK(GlobalChoice)->Unit(benchmark::kMillisecond)->Iterations(2000);
BENCHMARK(GlobalUpkeepAndChoice)->Unit(benchmark::kMillisecond)->Iterations(2000);
BENCHMARK(GlobalRebuildFullMap)->Unit(benchmark::kMillisecond);
BENCHMARK(GlobalChoiceNearlyFullMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rb5

BENCHMARK_MAIN();

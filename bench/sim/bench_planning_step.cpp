// rb5_bench_planning: issue 11's planning step (Explorer::update, frontier upkeep and target
// choice included) on one core, over a recorded step sequence of a real run on the largest map
// of the shared data (mine_bruceton, 3350 m^2; RB5_BENCH_MAP=path/map.yaml for another).
//
// Recording (once, before the benchmark): `rb5 explore`'s run as it is by default (planner rb5,
// 2 Hz, SLAM pose, seed 1, latency 0.05 s, busy 0.05) for RB5_BENCH_SIM_S simulated seconds
// (default 600), with the planner wrapped to log every call the simulator makes: each planning
// step's scan (perception's output), pose and time, each control tick's pose and time and the
// command it gave, hand-overs and pose jumps.
// Replay (each iteration): a fresh Explorer with the same configuration gets the same calls in
// the same order; only the update calls are timed, in this thread's CPU time (the machine is
// shared: wall time is not the code's). The replay checks that every control command equals the
// recorded one (else the benchmark fails: the replay would not be the run).
// Counters: steps, mean_cpu_ms, p99_cpu_ms, max_cpu_ms (the target: mean <= 5 ms, max <= 50 ms),
// max_step and max_time_s (where the slowest step is), max_state (ExplorerState of that step's
// result), allocs_per_step (heap allocations per update after the first 20 steps).
// Perception (depth image -> scan) is not in the replay: it is `rb5_bench_core`'s
// Perception/Depth, a constant per frame.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "baselines/common/exploration_planner.hpp"
#include "common/allocation_counter.hpp"
#include "explorer/explorer.hpp"
#include "sim/simulation.hpp"
#include "sim/world_loader.hpp"

namespace rb5 {
namespace {

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct UpdateCall {
  Scan scan;
  Pose2 pose_map;
  double time_s = 0.0;
};
struct ControlCall {
  Pose2 pose_map;
  double time_s = 0.0;
  WheelCommand command;  ///< what the recorded run's explorer answered
};
enum class Event { kTakeManual, kHandBack, kPoseJump };
using Call = std::variant<UpdateCall, ControlCall, Event>;

struct Recording {
  Config core;  ///< the configuration the run's Explorer was made with
  std::vector<Call> calls;
  std::size_t updates = 0;
  double sim_s = 0.0;
  std::string map;
};

// The run's planner, logging each call the simulator makes (after it: an update's scan is the
// explorer's last_scan(), the perception output it planned on).
class RecordingPlanner final : public baselines::ExplorationPlanner {
 public:
  RecordingPlanner(std::unique_ptr<baselines::ExplorationPlanner> inner, Recording& out)
      : inner_(std::move(inner)), out_(out) {}
  const char* name() const override { return inner_->name(); }
  void update(const DepthImageView& depth, const Pose2& pose_map, double time_s) override {
    inner_->update(depth, pose_map, time_s);
    out_.calls.emplace_back(UpdateCall{inner_->last_scan(), pose_map, time_s});
    ++out_.updates;
  }
  WheelCommand control(const Pose2& pose_map, double time_s) override {
    const WheelCommand c = inner_->control(pose_map, time_s);
    out_.calls.emplace_back(ControlCall{pose_map, time_s, c});
    return c;
  }
  ExplorerState state() const override { return inner_->state(); }
  std::string stuck_reason() const override { return inner_->stuck_reason(); }
  void take_manual() override {
    inner_->take_manual();
    out_.calls.emplace_back(Event::kTakeManual);
  }
  void hand_back() override {
    inner_->hand_back();
    out_.calls.emplace_back(Event::kHandBack);
  }
  void notify_pose_jump() override {
    inner_->notify_pose_jump();
    out_.calls.emplace_back(Event::kPoseJump);
  }
  const Scan& last_scan() const override { return inner_->last_scan(); }
  const Pose2& last_scan_pose() const override { return inner_->last_scan_pose(); }

 private:
  std::unique_ptr<baselines::ExplorationPlanner> inner_;
  Recording& out_;
};

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    r.map =
        env_or("RB5_BENCH_MAP", std::string(RB5_SHARED_DATA_DIR) + "/maps/mine_bruceton/map.yaml");
    r.sim_s = std::stod(env_or("RB5_BENCH_SIM_S", "600"));
    const sim::World world = sim::load_world(r.map);
    sim::SimulationConfig config;  // as `rb5 explore` runs by default
    config.compute.planning_rate_hz = 2.0;
    config.compute.latency_mean_s = 0.05;
    config.compute.latency_jitter_s = 0.6 * 0.05;
    config.compute.busy_probability = 0.05;
    config.seed = 1;
    config.max_time_s = r.sim_s;
    config.pose_mode = sim::PoseMode::kSlam;
    config.planner.kind = baselines::PlannerKind::kRb5;
    config.wrap_planner = [&r](std::unique_ptr<baselines::ExplorationPlanner> p,
                               const Config& core) {
      r.core = core;
      return std::make_unique<RecordingPlanner>(std::move(p), r);
    };
    sim::Simulation simulation(world, config);
    simulation.run();
    std::fprintf(stderr,
                 "rb5_bench_planning: recorded %zu planning steps, %zu calls, %.0f s on %s\n",
                 r.updates, r.calls.size(), simulation.time_s(), r.map.c_str());
    return r;
  }();
  return rec;
}

void PlanningStep(benchmark::State& state) {
  const Recording& rec = recording();
  constexpr std::size_t kWarmSteps = 20;  // the first steps size the buffers
  std::vector<double> ms;
  ms.reserve(rec.updates);
  for (auto _ : state) {
    Explorer explorer(rec.core);
    ms.clear();
    double max_ms = -1.0, max_time_s = 0.0;
    std::size_t max_step = 0;
    int max_state = 0;
    std::int64_t steady_allocs = 0;
    bool diverged = false;
    for (const Call& call : rec.calls) {
      if (const auto* u = std::get_if<UpdateCall>(&call)) {
        const std::int64_t a0 = allocation_count();
        const double t0 = thread_cpu_ms();
        const ExplorerOutput& out = explorer.update(u->scan, u->pose_map, u->time_s);
        const double step_ms = thread_cpu_ms() - t0;
        if (ms.size() >= kWarmSteps) steady_allocs += allocation_count() - a0;
        if (step_ms > max_ms) {
          max_ms = step_ms;
          max_step = ms.size();
          max_time_s = u->time_s;
          max_state = static_cast<int>(out.state);
        }
        ms.push_back(step_ms);
      } else if (const auto* c = std::get_if<ControlCall>(&call)) {
        if (!(explorer.control(c->pose_map, c->time_s) == c->command)) {
          diverged = true;
          break;
        }
      } else {
        switch (std::get<Event>(call)) {
          case Event::kTakeManual:
            explorer.take_manual();
            break;
          case Event::kHandBack:
            explorer.hand_back();
            break;
          case Event::kPoseJump:
            explorer.notify_pose_jump();
            break;
        }
      }
    }
    if (diverged) {
      state.SkipWithError("the replay's commands differ from the recorded run's");
      return;
    }
    double sum = 0.0;
    for (const double m : ms) sum += m;
    state.SetIterationTime(1e-3 * sum);
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const double n = static_cast<double>(std::max<std::size_t>(1, ms.size()));
    state.counters["steps"] = static_cast<double>(ms.size());
    state.counters["mean_cpu_ms"] = sum / n;
    state.counters["p99_cpu_ms"] =
        sorted.empty() ? 0.0 : sorted[static_cast<std::size_t>(0.99 * (sorted.size() - 1))];
    state.counters["max_cpu_ms"] = max_ms;
    state.counters["max_step"] = static_cast<double>(max_step);
    state.counters["max_time_s"] = max_time_s;
    state.counters["max_state"] = max_state;
    state.counters["allocs_per_step"] =
        ms.size() > kWarmSteps
            ? static_cast<double>(steady_allocs) / static_cast<double>(ms.size() - kWarmSteps)
            : 0.0;
  }
}

BENCHMARK(PlanningStep)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);

}  // namespace
}  // namespace rb5

BENCHMARK_MAIN();

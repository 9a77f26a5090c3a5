// `rb5 explore`: a simulated exploration run (the main job). Without arguments it runs the
// shipped worlds/hallway-loop.yaml; see docs/simulator.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/explore_station.hpp"
#include "cli/option_checks.hpp"
#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "sim/map_outside.hpp"
#include "sim/run_report.hpp"
#include "sim/simulation.hpp"
#include "sim/world_loader.hpp"
#include "sim/world_paths.hpp"

namespace rb5::cli {

namespace {

struct ExploreOptions {
  std::string world = "hallway-loop";
  std::string planner = "rb5";
  double rate_hz = 2.0;
  std::uint64_t seed = 1;
  double max_time_s = 1200.0;
  std::string out_dir = "out";
  std::string config_path;
  std::string pose = "slam";
  std::vector<double> start;  // x_m, y_m, yaw_deg
  double latency_s = sim::ComputeModelConfig{}.latency_mean_s;
  double busy_probability = sim::ComputeModelConfig{}.busy_probability;
  double map_wall_height_m = 2.5;
  std::vector<double> boundary;  // x1,y1,x2,y2,... [m, map]
  std::string boundary_file;
  bool outside_from_border = false;
  double outside_gap_m = sim::WorldLoadOptions{}.map_outside_gap_m;
  bool quiet = false;
  std::string station;  ///< [ADDR]:PORT: the base station's page attached (explore_station.hpp)
  std::string station_users;  ///< its users file ("": a one-off user)
};

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void print_progress(const sim::Simulation& s, bool final_line) {
  const double c = s.coverage();
  constexpr int kWidth = 24;
  const int filled = std::clamp(static_cast<int>(c * kWidth + 0.5), 0, kWidth);
  std::fprintf(stderr, "\r[%s%s] %5.1f %% coverage  t = %6.1f s  d = %6.1f m  %-10s%s",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(kWidth - filled), '-').c_str(), 100.0 * c,
               s.time_s(), s.metrics().distance_m, to_string(s.planner().state()),
               final_line ? "\n" : "");
  std::fflush(stderr);
}

int run_explore(const ExploreOptions& o) {
  Config core;
  if (!o.config_path.empty()) core = load_config_yaml(o.config_path);
  // Before the run, not after it: an --out that is a file or cannot be written into.
  sim::prepare_output_folder(o.out_dir);
  const std::string world_path = sim::resolve_world_path(o.world);
  sim::WorldLoadOptions load;
  load.robot = core.robot;
  load.map_wall_height_m = o.map_wall_height_m;
  if (!o.boundary.empty()) load.map_boundary_map = sim::boundary_from_numbers(o.boundary);
  if (!o.boundary_file.empty()) load.map_boundary_map = sim::read_boundary_file(o.boundary_file);
  load.map_outside_from_border = o.outside_from_border;
  load.map_outside_gap_m = o.outside_gap_m;
  sim::World world = sim::load_world(world_path, load);
  for (const std::string& w : world.warnings) std::fprintf(stderr, "rb5: warning: %s\n", w.c_str());
  if (!o.start.empty()) {
    if (o.start.size() != 3) throw std::runtime_error("--start takes X_M,Y_M,YAW_DEG");
    world.start_map = {o.start[0], o.start[1], wrap_angle(deg_to_rad(o.start[2]))};
    sim::check_start_pose(world, core.robot);
  }

  if (!o.station.empty()) {
    if (o.planner != "rb5")
      throw std::runtime_error("rb5 explore --station runs the rb5 robot program, not --planner " +
                               o.planner);
    return run_explore_station(
        world, core, {o.station, o.station_users, o.seed, o.max_time_s, o.out_dir, o.quiet});
  }
  sim::SimulationConfig config;
  config.core = core;
  config.compute.planning_rate_hz = o.rate_hz;
  config.compute.latency_mean_s = o.latency_s;
  config.compute.latency_jitter_s = 0.6 * o.latency_s;
  config.compute.busy_probability = o.busy_probability;
  config.seed = o.seed;
  config.max_time_s = o.max_time_s;
  config.pose_mode = o.pose == "perfect" ? sim::PoseMode::kPerfect : sim::PoseMode::kSlam;
  config.planner.kind = baselines::parse_planner_kind(o.planner);

  if (!o.quiet) {
    std::fprintf(stderr, "rb5 explore: %s (%s), planner %s, planning %.1f Hz, pose %s, seed %llu\n",
                 world.name.c_str(), world_path.c_str(), o.planner.c_str(), o.rate_hz,
                 o.pose.c_str(), static_cast<unsigned long long>(o.seed));
  }
  sim::Simulation simulation(world, config);
  double next_print = 0.0;
  simulation.run(
      [&](const sim::Simulation& s) {
        if (o.quiet) return;
        const double now = wall_s();
        if (now < next_print && !s.finished()) return;
        next_print = now + 0.2;
        print_progress(s, s.finished());
      },
      1.0);
  sim::write_run_report(simulation, o.out_dir);
  const sim::RunMetrics& m = simulation.metrics();
  std::printf(
      "%s: %s after %.1f s simulated (%.1f s wall): coverage %.1f %%, collisions %d, "
      "interventions %d, stuck events %d, distance %.1f m, t90 %s, planning %zu steps "
      "(mean %.2f ms, max %.2f ms)\n",
      m.world.c_str(), m.end_reason.c_str(), m.sim_time_s, m.wall_time_s, 100.0 * m.coverage,
      m.collisions, m.interventions, m.stuck_events, m.distance_m,
      m.t90_s ? (std::to_string(static_cast<int>(*m.t90_s)) + " s").c_str() : "not reached",
      m.planning_steps, m.planning_ms_mean, m.planning_ms_max);
  std::printf(
      "wrote "
      "%s/{metrics.json,trajectory.csv,coverage_stack.json,exploration.svg,exploration.png}\n",
      o.out_dir.c_str());
  return 0;
}

}  // namespace

void add_explore_command(CLI::App& app) {
  auto options = std::make_shared<ExploreOptions>();
  CLI::App* cmd = app.add_subcommand(
      "explore",
      "Simulated exploration (the main job): runs the explorer in a world and writes metrics, "
      "trajectory, coverage stack and a picture");
  cmd->add_option("--world", options->world,
                  "rb5 world or ROS map_server YAML, or a shipped world's name (worlds/)")
      ->capture_default_str();
  cmd->add_option("--planner", options->planner,
                  "exploration decision: rb5, or a baseline (frontier: explore_lite + move_base, "
                  "frontier-spin: the same turning a full turn at each goal, gap: the authors' "
                  "gap follower)")
      ->check(CLI::IsMember(baselines::planner_names()))
      ->capture_default_str();
  cmd->add_option("--rate", options->rate_hz, "planning rate [Hz], 0.5-10")
      ->check(finite_in(0.5, 10.0))
      ->capture_default_str();
  cmd->add_option("--seed", options->seed, "random seed (noise, slip, drift, busy periods)")
      ->check(uint64_text())
      ->capture_default_str();
  cmd->add_option("--max-time", options->max_time_s, "simulated time limit [s]")
      ->check(finite_positive())
      ->capture_default_str();
  cmd->add_option("--out", options->out_dir, "output folder")->capture_default_str();
  cmd->add_option("--config", options->config_path, "exploration-core configuration YAML");
  cmd->add_option("--pose", options->pose, "pose source given to the explorer")
      ->check(CLI::IsMember({"perfect", "slam"}))
      ->capture_default_str();
  cmd->add_option("--start", options->start,
                  "start pose X_M,Y_M,YAW_DEG (maps pick one themselves)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--latency", options->latency_s, "mean frame-to-plan latency [s]")
      ->check(finite_in(0.0, 5.0))
      ->capture_default_str();
  cmd->add_option("--busy", options->busy_probability,
                  "chance per planning step that the computer turns busy for ~1 s")
      ->check(finite_in(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--map-wall-height", options->map_wall_height_m,
                  "height of occupied map_server cells [m]")
      ->check(finite_positive(1000.0))
      ->capture_default_str();
  cmd->add_option("--boundary", options->boundary,
                  "map_server maps: the building's outline X1,Y1,X2,Y2,... [m]; outside is unknown")
      ->delimiter(',');
  cmd->add_option("--boundary-file", options->boundary_file,
                  "map_server maps: the building's outline from a YAML 'boundary: [[x, y], ...]'")
      ->excludes("--boundary");
  cmd->add_flag("--outside-from-border", options->outside_from_border,
                "map_server maps: free space connected to the image border is outside (unknown)");
  cmd->add_option("--outside-gap", options->outside_gap_m,
                  "with --outside-from-border: gaps in the outer wall narrower than this hold [m]")
      ->check(CLI::Range(0.05, 20.0))
      ->capture_default_str();
  cmd->add_flag("--quiet", options->quiet, "no progress bar");
  cmd->add_option("--station", options->station,
                  "[ADDR]:PORT (e.g. :8080): real time, with the base station's page at that "
                  "address, joined through the emulated RN2903 pair; a person watches the robot "
                  "and takes over when it asks for help (docs/station.md). The robot program of "
                  "`rb5 robot --sim` (--config's planning period; --rate, --latency, --busy, "
                  "--pose do not apply)");
  cmd->add_option("--station-users", options->station_users,
                  "with --station: the users file (rb5 station adduser); default: a one-off "
                  "user 'operator' with a random password printed at the start")
      ->check(CLI::ExistingFile);
  cmd->callback([options] {
    const int rc = run_explore(*options);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace rb5::cli

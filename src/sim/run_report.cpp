#include "sim/run_report.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/exploration_figure.hpp"

namespace rb5::sim {

namespace {

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json pose_json(const Pose2& p) {
  return {p.x_m, p.y_m, p.yaw_rad};
}

}  // namespace

// Writes `text` to `path` and checks every step, the final flush and close included (a full
// disk shows only there).
void write_checked_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot open the file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  const bool written = static_cast<bool>(out);
  out.close();
  if (!written || out.fail()) {
    throw std::runtime_error(path.string() + ": could not write the file (disk full?)");
  }
}

std::string trajectory_csv(const std::vector<TrajectorySample>& samples) {
  std::ostringstream out;
  out << "time_s,true_x_m,true_y_m,true_yaw_rad,slam_x_m,slam_y_m,slam_yaw_rad,coverage,state,"
         "manual,distance_m\n";
  for (const TrajectorySample& s : samples) {
    out << s.time_s << ',' << s.true_map.x_m << ',' << s.true_map.y_m << ',' << s.true_map.yaw_rad
        << ',' << s.slam_map.x_m << ',' << s.slam_map.y_m << ',' << s.slam_map.yaw_rad << ','
        << s.coverage << ',' << to_string(s.state) << ',' << (s.manual ? 1 : 0) << ','
        << s.distance_m << '\n';
  }
  return out.str();
}

nlohmann::json path_json(const PathFunction& phi) {
  if (const auto* line = std::get_if<LinePath>(&phi)) {
    return {{"type", "line"},
            {"point_map", {line->point_map.x(), line->point_map.y()}},
            {"heading_rad", line->heading_rad}};
  }
  if (const auto* circle = std::get_if<CirclePath>(&phi)) {
    return {{"type", "circle"},
            {"centre_map", {circle->centre_map.x(), circle->centre_map.y()}},
            {"radius_m", circle->radius_m}};
  }
  const auto& cubic = std::get<CubicPath>(phi);
  return {{"type", "cubic"},
          {"origin_map", pose_json(cubic.origin_map)},
          {"a", cubic.a},
          {"b", cubic.b},
          {"c", cubic.c},
          {"d", cubic.d},
          {"x_end_m", cubic.x_end_m}};
}

nlohmann::json metrics_json(const Simulation& sim) {
  const RunMetrics& m = sim.metrics();
  nlohmann::json interventions = nlohmann::json::array();
  for (const Intervention& iv : sim.interventions()) {
    interventions.push_back({{"start_s", iv.start_s},
                             {"end_s", iv.end_s},
                             {"start_true_map", pose_json(iv.start_true_map)},
                             {"reason", iv.reason},
                             {"cause", iv.cause},
                             {"start_map", pose_json(iv.start_map)},
                             {"driven_m", iv.driven_m},
                             {"gave_up", iv.gave_up}});
  }
  nlohmann::json collisions = nlohmann::json::array();
  for (const CollisionEvent& c : sim.collision_log()) {
    collisions.push_back({{"time_s", c.time_s},
                          {"true_map", pose_json(c.true_map)},
                          {"command", {c.command.linear_mps, c.command.angular_radps}},
                          {"state", to_string(c.state)},
                          {"manual", c.manual}});
  }
  return {{"world", m.world},
          {"planner", m.planner},
          {"end_reason", m.end_reason},
          {"coverage", m.coverage},
          {"reachable_free_area_m2", m.reachable_free_area_m2},
          {"collisions", m.collisions},
          {"interventions", m.interventions},
          {"intervention_log", interventions},
          {"collision_log", collisions},
          {"stuck_events", m.stuck_events},
          {"recoveries", m.recoveries},
          {"loop_closures", m.loop_closures},
          {"distance_m", m.distance_m},
          {"sim_time_s", m.sim_time_s},
          {"wall_time_s", m.wall_time_s},
          {"t90_s", optional_json(m.t90_s)},
          {"t99_s", optional_json(m.t99_s)},
          {"distance_to_90_m", optional_json(m.distance_to_90_m)},
          {"interventions_per_hour", m.interventions_per_hour},
          {"standing_s", m.standing_s},
          {"standing_max_s", m.standing_max_s},
          {"planning_rate_hz", m.planning_rate_hz},
          {"planning_steps", m.planning_steps},
          {"planning_skipped", m.planning_skipped},
          {"planning_ms_mean", m.planning_ms_mean},
          {"planning_ms_max", m.planning_ms_max},
          {"goal_reached", m.goal_reached},
          {"final_pose_error_m", m.final_pose_error_m},
          {"max_pose_error_m", m.max_pose_error_m},
          {"explorer_state", to_string(sim.planner().state())}};
}

nlohmann::json coverage_stack_json(const Simulation& sim) {
  nlohmann::json stack = nlohmann::json::array();
  if (sim.metrics().planner != "rb5") return stack;  // the baselines keep no coverage stack
  for (const CoverageEntry& e : sim.explorer().coverage_stack()) {
    stack.push_back(
        {{"time_s", e.time_s}, {"pose_map", pose_json(e.pose_map)}, {"phi", path_json(e.phi)}});
  }
  return stack;
}

void prepare_output_folder(const std::string& out_dir) {
  const std::filesystem::path dir(out_dir);
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw std::runtime_error(out_dir + ": the output folder exists and is not a folder");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the output folder: " + ec.message());
  // Writable? A probe file, removed again (a read-only folder fails here, not after the run).
  const std::filesystem::path probe = dir / ".rb5-write-probe";
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    out << "probe\n";
    out.close();
    if (out.fail()) {
      std::filesystem::remove(probe, ec);
      throw std::runtime_error(out_dir + ": cannot write into the output folder");
    }
  }
  std::filesystem::remove(probe, ec);
}

void write_run_report(const Simulation& sim, const std::string& out_dir) {
  prepare_output_folder(out_dir);
  const std::filesystem::path dir(out_dir);
  write_checked_file(dir / "metrics.json", metrics_json(sim).dump(2) + "\n");
  write_checked_file(dir / "coverage_stack.json", coverage_stack_json(sim).dump(1) + "\n");
  write_checked_file(dir / "trajectory.csv", trajectory_csv(sim.trajectory()));
  write_exploration_figure(sim, (dir / "exploration.svg").string(),
                           (dir / "exploration.png").string());
}

}  // namespace rb5::sim

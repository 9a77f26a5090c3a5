// Writes a finished run's files (the simulator's output adapter):
//  - metrics.json: RunMetrics (coverage, collisions, interventions, stuck_events, distance_m,
//    sim_time_s, wall_time_s, t90_s/t99_s and distance_to_90_m (null when not reached),
//    interventions_per_hour, planning_* ...);
//  - trajectory.csv: time, true and SLAM pose, coverage, explorer state, manual flag, distance
//    driven so far (the coverage-over-distance series);
//  - coverage_stack.json: the coverage stack <phi, t> (each chosen phi with its time);
//  - exploration.svg and exploration.png (see exploration_figure.hpp).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/simulation.hpp"

namespace rb5::sim {

nlohmann::json metrics_json(const Simulation& sim);
nlohmann::json coverage_stack_json(const Simulation& sim);
/// A path function as JSON: {"type": "line"|"circle"|"cubic", parameters in the map frame}.
nlohmann::json path_json(const PathFunction& phi);

/// Writes `text` to `path`, checking every step (the final flush included: a full disk shows
/// only there). Throws std::runtime_error naming the file.
void write_checked_file(const std::filesystem::path& path, const std::string& text);
/// trajectory.csv's text (header + one row per sample).
std::string trajectory_csv(const std::vector<TrajectorySample>& samples);

/// Checks before a run that `out_dir` is a folder (created if missing) that can be written into.
/// Throws std::runtime_error naming it (an existing file, no permission).
void prepare_output_folder(const std::string& out_dir);

/// Writes all files into `out_dir` (created if missing). Every write is checked, the last flush
/// included: throws std::runtime_error naming the file that could not be written (a full disk).
void write_run_report(const Simulation& sim, const std::string& out_dir);

}  // namespace rb5::sim

// The sweep of `rb5 bench`: every combination of world, planner, rate and seed, in a fixed order,
// each with the folder name its results live in; the slice a shard runs; the parsing of the
// command line's lists. Plain data only: no files, no processes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rb5::bench {

/// A world of the sweep: its label (names the run folders and the report's rows) and its file.
struct BenchWorld {
  std::string label;
  std::string path;
};

/// One run: `rb5 explore --world path [--planner planner] --rate rate_hz --seed seed
/// [--config config_path]`.
struct BenchRun {
  BenchWorld world;
  std::string planner;
  double rate_hz = 2.0;
  std::uint64_t seed = 1;
  double max_time_s = 1200.0;
  /// The exploration-core YAML every run is given (`rb5 explore --config`); empty: the defaults.
  std::string config_path;
};

struct BenchGrid {
  std::vector<BenchWorld> worlds;
  std::vector<std::string> planners;
  std::vector<double> rates_hz;
  std::vector<std::uint64_t> seeds;
  double max_time_s = 1200.0;
  std::string config_path;  ///< see BenchRun::config_path
};

/// The planners `rb5 explore --planner` knows (rb5 is the paper's explorer, the default).
const std::vector<std::string>& known_planners();

/// Every combination, ordered by world (as given), planner, rate, seed. Throws
/// std::invalid_argument naming an empty list, an unknown planner, a rate outside 0.5-10 Hz,
/// a duplicate world label or a non-positive max time.
std::vector<BenchRun> make_plan(const BenchGrid& grid);

/// "<label>__<planner>__<rate>hz__s<seed>", e.g. "mit_csail__rb5__2hz__s1" (the label's
/// characters other than letters, digits, '-', '_' and '.' become '_').
std::string run_folder_name(const BenchRun& run);

/// A rate as the folder names and the report print it: "0.5", "2", "10".
std::string rate_text(double rate_hz);

struct Shard {
  std::size_t index = 1;  ///< 1-based
  std::size_t count = 1;
};

/// "i/n" with 1 <= i <= n. Throws std::invalid_argument naming the text.
Shard parse_shard(const std::string& text);
/// The runs of shard i/n: every n-th run of the plan starting with the i-th (round robin, so
/// each shard gets a mix of worlds and planners).
std::vector<BenchRun> shard_of(const std::vector<BenchRun>& plan, const Shard& shard);

/// "1-3", "1,2,5" or "1-3,7". Throws std::invalid_argument naming the text.
std::vector<std::uint64_t> parse_seeds(const std::string& text);
/// "0.5,1,2,10". Throws std::invalid_argument naming the text.
std::vector<double> parse_rates(const std::string& text);
/// "rb5,frontier,gap". Throws std::invalid_argument naming an unknown planner.
std::vector<std::string> parse_planners(const std::string& text);

}  // namespace rb5::bench

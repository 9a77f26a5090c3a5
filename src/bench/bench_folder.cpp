#include "bench/bench_folder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sim/world_paths.hpp"

namespace rb5::bench {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write the file");
}

nlohmann::json read_json(const fs::path& path) {
  const std::string text = read_text(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not valid JSON: " + e.what());
  }
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  fields.push_back(cur);
  return fields;
}

}  // namespace

std::vector<BenchWorld> find_worlds(const std::vector<std::string>& args) {
  std::vector<fs::path> files;
  for (const std::string& arg : args) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::recursive_directory_iterator(arg, ec)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml")) found.push_back(e.path());
      }
      if (ec) throw std::runtime_error(arg + ": cannot list the folder: " + ec.message());
      if (found.empty()) throw std::runtime_error(arg + ": no world or map YAML in the folder");
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.emplace_back(sim::resolve_world_path(arg));  // throws naming where it looked
    }
  }
  std::map<fs::path, int> per_folder;
  for (fs::path& f : files) {
    f = fs::absolute(f).lexically_normal();
    ++per_folder[f.parent_path()];
  }
  std::vector<BenchWorld> worlds;
  std::map<std::string, int> uses;
  for (const fs::path& f : files) {
    const std::string folder = f.parent_path().filename().string();
    const std::string stem = f.stem().string();
    const bool by_folder = stem == "map" || per_folder[f.parent_path()] == 1;
    worlds.push_back({by_folder && !folder.empty() ? folder : stem, f.string()});
    ++uses[worlds.back().label];
  }
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    if (uses[worlds[i].label] > 1) {
      const fs::path f(worlds[i].path);
      worlds[i].label = f.parent_path().filename().string() + "-" + f.stem().string();
    }
  }
  // The same file named twice is one world.
  std::vector<BenchWorld> unique;
  for (const BenchWorld& w : worlds) {
    const bool seen = std::any_of(unique.begin(), unique.end(),
                                  [&](const BenchWorld& u) { return u.path == w.path; });
    if (!seen) unique.push_back(w);
  }
  return unique;
}

nlohmann::json run_json(const BenchRun& run) {
  return {{"world", run.world.label}, {"world_path", run.world.path},
          {"planner", run.planner},   {"rate_hz", run.rate_hz},
          {"seed", run.seed},         {"max_time_s", run.max_time_s},
          {"config", run.config_path}};
}

BenchRun run_from_json(const nlohmann::json& j, const std::string& where) {
  try {
    BenchRun r;
    r.world.label = j.at("world").get<std::string>();
    r.world.path = j.at("world_path").get<std::string>();
    r.planner = j.at("planner").get<std::string>();
    r.rate_hz = j.at("rate_hz").get<double>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.max_time_s = j.at("max_time_s").get<double>();
    // Run folders made before --config existed ran on the defaults.
    r.config_path = j.value("config", std::string());
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
}

bool run_finished(const std::string& out_dir, const BenchRun& run) {
  const fs::path dir = fs::path(out_dir) / run_folder_name(run);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "metrics.json", ec) ||
      !fs::is_regular_file(dir / "run.json", ec)) {
    return false;
  }
  try {
    const BenchRun done = run_from_json(read_json(dir / "run.json"), (dir / "run.json").string());
    return run_json(done) == run_json(run);
  } catch (const std::runtime_error&) {
    return false;
  }
}

nlohmann::json timed_out_metrics(const BenchRun& run, double wall_s, double timeout_s) {
  return {{"end_reason", "timed_out"}, {"timed_out", true},      {"wall_time_s", wall_s},
          {"timeout_s", timeout_s},    {"planner", run.planner}, {"world", run.world.label}};
}

double recorded_timeout_s(const std::string& out_dir, const BenchRun& run) {
  const fs::path dir = fs::path(out_dir) / run_folder_name(run);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "metrics.json", ec)) return 0.0;
  try {
    const nlohmann::json m = read_json(dir / "metrics.json");
    if (m.value("end_reason", std::string()) != "timed_out") return 0.0;
    return m.value("timeout_s", 0.0);
  } catch (const std::exception&) {
    return 0.0;
  }
}

std::vector<RunResult> load_results(const std::string& dir) {
  std::vector<RunResult> results;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory() || e.path().extension() == ".partial") continue;
    const fs::path run = e.path() / "run.json", metrics = e.path() / "metrics.json";
    if (!fs::is_regular_file(run) || !fs::is_regular_file(metrics)) continue;
    const nlohmann::json run_j = read_json(run);
    RunResult r{run_from_json(run_j, run.string()), read_json(metrics)};
    if (run_j.contains("cpu_time_s") && run_j["cpu_time_s"].is_number()) {
      r.cpu_time_s = run_j["cpu_time_s"].get<double>();
    }
    results.push_back(std::move(r));
  }
  if (ec) throw std::runtime_error(dir + ": cannot list the bench folder: " + ec.message());
  sort_results(results);
  return results;
}

void read_coverage_series(const std::string& run_dir, PlotLine& over_time,
                          PlotLine& over_distance) {
  const fs::path path = fs::path(run_dir) / "trajectory.csv";
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv_line(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_t = column("time_s"), c_cov = column("coverage"), c_d = column("distance_m");
  const int c_x = column("true_x_m"), c_y = column("true_y_m");
  if (c_t < 0 || c_cov < 0 || (c_d < 0 && (c_x < 0 || c_y < 0))) {
    throw std::runtime_error(path.string() + ": no time_s, coverage or distance columns");
  }
  over_time.x.clear();
  over_time.coverage.clear();
  over_distance.x.clear();
  over_distance.coverage.clear();
  double d = 0.0, px = 0.0, py = 0.0;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv_line(line);
    auto num = [&](int c) {
      if (c < 0 || static_cast<std::size_t>(c) >= f.size()) {
        throw std::runtime_error(path.string() + ":" + std::to_string(row) + ": too few fields");
      }
      try {
        return std::stod(f[static_cast<std::size_t>(c)]);
      } catch (const std::exception&) {
        throw std::runtime_error(path.string() + ":" + std::to_string(row) + ": '" +
                                 f[static_cast<std::size_t>(c)] + "' is not a number");
      }
    };
    if (c_d >= 0) {
      d = num(c_d);
    } else {
      const double x = num(c_x), y = num(c_y);
      if (!over_time.x.empty()) d += std::hypot(x - px, y - py);
      px = x;
      py = y;
    }
    over_time.x.push_back(num(c_t));
    over_time.coverage.push_back(num(c_cov));
    over_distance.x.push_back(d);
    over_distance.coverage.push_back(over_time.coverage.back());
  }
}

void write_bench_outputs(const std::string& dir, std::vector<RunResult> results,
                         const ReportOptions& options) {
  sort_results(results);
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "figures", ec);
  if (ec) throw std::runtime_error(dir + "/figures: cannot create the folder: " + ec.message());
  write_text(fs::path(dir) / "results.csv", results_csv(results));
  write_text(fs::path(dir) / "report.md", report_md(results, options));
  if (!options.with_figures) return;
  std::map<std::pair<std::string, double>, std::pair<std::vector<PlotLine>, std::vector<PlotLine>>>
      groups;
  for (const RunResult& r : results) {
    if (timed_out(r)) continue;  // killed: no trajectory.csv
    PlotLine t{r.run.planner, {}, {}}, d{r.run.planner, {}, {}};
    read_coverage_series((fs::path(dir) / run_folder_name(r.run)).string(), t, d);
    auto& g = groups[{r.run.world.label, r.run.rate_hz}];
    g.first.push_back(std::move(t));
    g.second.push_back(std::move(d));
  }
  for (const auto& [key, lines] : groups) {
    const std::string title = key.first + ", " + rate_text(key.second) + " Hz";
    write_coverage_plot(lines.first, title, "time [s]",
                        (fs::path(dir) / coverage_time_figure(key.first, key.second)).string());
    write_coverage_plot(lines.second, title, "distance [m]",
                        (fs::path(dir) / coverage_distance_figure(key.first, key.second)).string());
  }
}

std::size_t copy_finished_runs(const std::string& from, const std::string& to) {
  std::size_t copied = 0;
  std::error_code ec;
  fs::create_directories(to, ec);
  if (ec) throw std::runtime_error(to + ": cannot create the folder: " + ec.message());
  if (fs::equivalent(from, to, ec)) return 0;
  for (const RunResult& r : load_results(from)) {
    if (run_finished(to, r.run)) continue;
    const std::string name = run_folder_name(r.run);
    fs::remove_all(fs::path(to) / name, ec);
    fs::copy(fs::path(from) / name, fs::path(to) / name, fs::copy_options::recursive, ec);
    if (ec)
      throw std::runtime_error(from + "/" + name + ": cannot copy to " + to + ": " + ec.message());
    ++copied;
  }
  return copied;
}

}  // namespace rb5::bench

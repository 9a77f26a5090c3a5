#include "bench/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace rb5::bench {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t planner_rank(const std::string& planner) {
  const auto& known = known_planners();
  return static_cast<std::size_t>(std::find(known.begin(), known.end(), planner) - known.begin());
}

std::string csv_field(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_array() || v.is_object()) return std::to_string(v.size());
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return v.dump();
}

/// A number from the metrics; null (not reached) or a missing key is infinity.
double number_or_inf(const nlohmann::json& m, const char* key) {
  const auto it = m.find(key);
  if (it == m.end() || !it->is_number()) return kInf;
  return it->get<double>();
}

std::string fmt(double v, int decimals) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "not reached";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string ratio(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || !(b > 0.0)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", a / b);
  return buf;
}

struct PlannerSummary {
  std::size_t seeds = 0;  ///< runs that finished (the medians are over these)
  std::size_t reached_90 = 0;
  std::size_t timed_out = 0;  ///< runs killed at the wall-clock limit
  double coverage = 0, t90 = 0, t99 = 0, d90 = 0, collisions = 0, interventions_ph = 0;
  double planning_mean = 0, planning_max = 0;
};

PlannerSummary summarise(const std::vector<const RunResult*>& all) {
  PlannerSummary s;
  std::vector<const RunResult*> runs;
  for (const RunResult* r : all) {
    if (timed_out(*r)) {
      ++s.timed_out;
    } else {
      runs.push_back(r);
    }
  }
  s.seeds = runs.size();
  auto med = [&](const char* key, double scale = 1.0) {
    std::vector<double> v;
    for (const RunResult* r : runs) v.push_back(scale * number_or_inf(r->metrics, key));
    return median(v);
  };
  for (const RunResult* r : runs) {
    if (std::isfinite(number_or_inf(r->metrics, "t90_s"))) ++s.reached_90;
  }
  s.coverage = med("coverage", 100.0);
  s.t90 = med("t90_s");
  s.t99 = med("t99_s");
  s.d90 = med("distance_to_90_m");
  s.collisions = med("collisions");
  s.interventions_ph = med("interventions_per_hour");
  s.planning_mean = med("planning_ms_mean");
  s.planning_max = med("planning_ms_max");
  return s;
}

using GroupKey = std::pair<std::string, double>;  // world label, rate

}  // namespace

bool timed_out(const RunResult& result) {
  return result.metrics.value("end_reason", std::string()) == "timed_out";
}

const std::vector<std::string>& wall_clock_keys() {
  static const std::vector<std::string> keys = {"wall_time_s", "planning_ms_mean",
                                                "planning_ms_max", "run_cpu_time_s"};
  return keys;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  if (n % 2 == 1) return values[n / 2];
  const double a = values[n / 2 - 1], b = values[n / 2];
  return std::isinf(b) ? b : 0.5 * (a + b);
}

void sort_results(std::vector<RunResult>& results) {
  std::sort(results.begin(), results.end(), [](const RunResult& a, const RunResult& b) {
    return std::make_tuple(a.run.world.label, planner_rank(a.run.planner), a.run.rate_hz,
                           a.run.seed) < std::make_tuple(b.run.world.label,
                                                         planner_rank(b.run.planner), b.run.rate_hz,
                                                         b.run.seed);
  });
}

std::string results_csv(const std::vector<RunResult>& results) {
  std::set<std::string> keys;
  for (const RunResult& r : results) {
    for (auto it = r.metrics.begin(); it != r.metrics.end(); ++it) keys.insert(it.key());
  }
  std::ostringstream out;
  out << "run,world_label,run_planner,run_rate_hz,run_seed,run_max_time_s,run_config,run_cpu_time_"
         "s";
  for (const std::string& k : keys) out << ',' << k;
  out << '\n';
  for (const RunResult& r : results) {
    out << csv_field(run_folder_name(r.run)) << ',' << csv_field(r.run.world.label) << ','
        << r.run.planner << ',' << rate_text(r.run.rate_hz) << ',' << r.run.seed << ','
        << nlohmann::json(r.run.max_time_s).dump() << ',' << csv_field(r.run.config_path) << ','
        << (std::isfinite(r.cpu_time_s) ? nlohmann::json(r.cpu_time_s).dump() : std::string());
    for (const std::string& k : keys) {
      out << ',';
      const auto it = r.metrics.find(k);
      if (it != r.metrics.end()) out << csv_field(*it);
    }
    out << '\n';
  }
  return out.str();
}

std::string coverage_time_figure(const std::string& label, double rate_hz) {
  BenchRun r;
  r.world.label = label;
  r.planner = "x";
  r.rate_hz = rate_hz;
  const std::string safe = run_folder_name(r).substr(0, run_folder_name(r).find("__"));
  return "figures/" + safe + "__" + rate_text(rate_hz) + "hz__coverage_time.png";
}

std::string coverage_distance_figure(const std::string& label, double rate_hz) {
  const std::string t = coverage_time_figure(label, rate_hz);
  return t.substr(0, t.size() - std::string("time.png").size()) + "distance.png";
}

namespace {

using Groups = std::map<GroupKey, std::map<std::size_t, std::vector<const RunResult*>>>;
using Summaries = std::map<GroupKey, std::map<std::size_t, PlannerSummary>>;

// The simulator's speed over the finished runs, and how many runs timed out.
void write_speed(std::ostringstream& out, const std::vector<RunResult>& results) {
  double sim_s = 0.0, cpu_s = 0.0;
  std::size_t timed = 0;
  std::size_t killed = 0;
  for (const RunResult& r : results) {
    if (timed_out(r)) {
      ++killed;
      continue;
    }
    if (!std::isfinite(r.cpu_time_s) || !(r.cpu_time_s > 0.0)) continue;
    sim_s += r.metrics.value("sim_time_s", 0.0);
    cpu_s += r.cpu_time_s;
    ++timed;
  }
  if (timed > 0) {
    out << "Simulator speed: " << fmt(sim_s, 0) << " s simulated in " << fmt(cpu_s, 0)
        << " s of CPU time over " << timed << " runs, " << fmt(sim_s / cpu_s, 0)
        << "x real time per core.\n\n";
  }
  if (killed > 0) {
    out << "**" << killed << " run" << (killed == 1 ? "" : "s")
        << " timed out** (killed at the bench's wall-clock limit per run; listed under Runs, "
           "left out of the medians: the seeds column counts the finished runs).\n\n";
  }
}

// One row per map x rate x planner; returns the summaries the ratios are made of.
Summaries write_planner_table(std::ostringstream& out, const Groups& groups) {
  out << "## Per map and planner\n\n"
         "| map | rate Hz | planner | seeds (reached 90 %) | coverage % | T90 s | T99 s | "
         "distance to 90 % m | collisions | interventions / h | planning ms mean | planning ms "
         "max |\n"
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  Summaries summaries;
  for (const auto& [key, by_planner] : groups) {
    for (const auto& [rank, runs] : by_planner) {
      const PlannerSummary s = summarise(runs);
      summaries[key][rank] = s;
      out << "| " << key.first << " | " << rate_text(key.second) << " | "
          << runs.front()->run.planner << " | " << s.seeds << " (" << s.reached_90 << ")"
          << (s.timed_out > 0 ? " + " + std::to_string(s.timed_out) + " timed out" : "") << " | "
          << fmt(s.coverage, 1) << " | " << fmt(s.t90, 0) << " | " << fmt(s.t99, 0) << " | "
          << fmt(s.d90, 0) << " | " << fmt(s.collisions, 1) << " | " << fmt(s.interventions_ph, 1)
          << " | " << fmt(s.planning_mean, 2) << " | " << fmt(s.planning_max, 2) << " |\n";
    }
  }

  return summaries;
}

void write_ratios(std::ostringstream& out, const Summaries& summaries) {
  const std::size_t rb5 = planner_rank("rb5"), frontier = planner_rank("frontier"),
                    gap = planner_rank("gap");
  out << "\n## Ratios of the medians (below 1: rb5 needs less)\n\n"
         "| map | rate Hz | distance to 90 % rb5 / frontier | T90 rb5 / frontier | "
         "distance to 90 % rb5 / gap | T90 rb5 / gap |\n"
         "| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [key, by_rank] : summaries) {
    auto get = [&](std::size_t rank, double PlannerSummary::*field) {
      const auto it = by_rank.find(rank);
      return it == by_rank.end() ? std::numeric_limits<double>::quiet_NaN() : it->second.*field;
    };
    out << "| " << key.first << " | " << rate_text(key.second) << " | "
        << ratio(get(rb5, &PlannerSummary::d90), get(frontier, &PlannerSummary::d90)) << " | "
        << ratio(get(rb5, &PlannerSummary::t90), get(frontier, &PlannerSummary::t90)) << " | "
        << ratio(get(rb5, &PlannerSummary::d90), get(gap, &PlannerSummary::d90)) << " | "
        << ratio(get(rb5, &PlannerSummary::t90), get(gap, &PlannerSummary::t90)) << " |\n";
  }
}

void write_figure_links(std::ostringstream& out, const Groups& groups) {
  out << "\n## Coverage over time and over distance (one line per planner and seed)\n\n";
  for (const auto& [key, by_planner] : groups) {
    out << "### " << key.first << ", " << rate_text(key.second) << " Hz\n\n"
        << "![coverage over time](" << coverage_time_figure(key.first, key.second) << ") "
        << "![coverage over distance](" << coverage_distance_figure(key.first, key.second)
        << ")\n\n";
  }
}

void write_runs(std::ostringstream& out, const std::vector<RunResult>& results) {
  out << "\n## Runs\n\n| run | end | coverage % | collisions | interventions | picture |\n"
         "| --- | --- | --- | --- | --- | --- |\n";
  for (const RunResult& r : results) {
    const std::string name = run_folder_name(r.run);
    const nlohmann::json& m = r.metrics;
    if (timed_out(r)) {
      out << "| " << name << " | timed out (" << fmt(m.value("wall_time_s", 0.0), 1)
          << " s wall, limit " << fmt(m.value("timeout_s", 0.0), 1) << " s) | - | - | - | [log]("
          << name << "/log.txt) |\n";
      continue;
    }
    out << "| " << name << " | " << m.value("end_reason", std::string("?")) << " | "
        << fmt(100.0 * m.value("coverage", 0.0), 1) << " | " << m.value("collisions", 0) << " | "
        << m.value("interventions", 0) << " | [exploration.png](" << name
        << "/exploration.png) |\n";
  }
}

}  // namespace

std::string report_md(const std::vector<RunResult>& results, const ReportOptions& options) {
  Groups groups;
  std::set<std::uint64_t> seeds;
  std::set<double> max_times;
  for (const RunResult& r : results) {
    groups[{r.run.world.label, r.run.rate_hz}][planner_rank(r.run.planner)].push_back(&r);
    seeds.insert(r.run.seed);
    max_times.insert(r.run.max_time_s);
  }
  std::ostringstream out;
  out << "# rb5 bench report\n\n";
  if (!options.command.empty()) out << "Made by `" << options.command << "`.\n\n";
  out << results.size() << " runs, " << groups.size() << " map x rate groups, seeds";
  for (std::uint64_t s : seeds) out << ' ' << s;
  out << ", max time";
  for (double t : max_times) out << ' ' << fmt(t, 0) << " s";
  out << ". Medians over seeds; \"not reached\" when half the seeds or more did not reach the "
         "level.\n\n";
  write_speed(out, results);
  write_ratios(out, write_planner_table(out, groups));
  if (options.with_figures) write_figure_links(out, groups);
  write_runs(out, results);
  return out.str();
}

}  // namespace rb5::bench

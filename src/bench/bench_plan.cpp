#include "bench/bench_plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace rb5::bench {

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return parts;
}

bool parse_u64(const std::string& s, std::uint64_t& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

const std::vector<std::string>& known_planners() {
  static const std::vector<std::string> planners = {"rb5", "frontier", "gap"};
  return planners;
}

std::vector<BenchRun> make_plan(const BenchGrid& grid) {
  if (grid.worlds.empty()) throw std::invalid_argument("bench: no worlds");
  if (grid.planners.empty()) throw std::invalid_argument("bench: no planners");
  if (grid.rates_hz.empty()) throw std::invalid_argument("bench: no rates");
  if (grid.seeds.empty()) throw std::invalid_argument("bench: no seeds");
  if (!(grid.max_time_s > 0.0)) throw std::invalid_argument("bench: max time must be positive");
  std::set<std::string> labels;
  for (const BenchWorld& w : grid.worlds) {
    if (!labels.insert(w.label).second) {
      throw std::invalid_argument("bench: two worlds are labelled '" + w.label + "' (" + w.path +
                                  ")");
    }
  }
  for (const std::string& p : grid.planners) {
    const auto& known = known_planners();
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      throw std::invalid_argument("bench: unknown planner '" + p + "' (rb5, frontier, gap)");
    }
  }
  for (double r : grid.rates_hz) {
    if (!(r >= 0.5 && r <= 10.0)) {
      throw std::invalid_argument("bench: rate " + rate_text(r) + " Hz is outside 0.5-10 Hz");
    }
  }
  std::vector<BenchRun> plan;
  for (const BenchWorld& w : grid.worlds) {
    for (const std::string& p : grid.planners) {
      for (double r : grid.rates_hz) {
        for (std::uint64_t s : grid.seeds)
          plan.push_back({w, p, r, s, grid.max_time_s, grid.config_path});
      }
    }
  }
  return plan;
}

std::string rate_text(double rate_hz) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", rate_hz);
  return buf;
}

std::string run_folder_name(const BenchRun& run) {
  std::string label = run.world.label;
  for (char& c : label) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) c = '_';
  }
  return label + "__" + run.planner + "__" + rate_text(run.rate_hz) + "hz__s" +
         std::to_string(run.seed);
}

Shard parse_shard(const std::string& text) {
  const std::vector<std::string> parts = split(text, '/');
  std::uint64_t i = 0, n = 0;
  if (parts.size() != 2 || !parse_u64(parts[0], i) || !parse_u64(parts[1], n) || i < 1 || i > n) {
    throw std::invalid_argument("bench: --shard '" + text + "' is not i/n with 1 <= i <= n");
  }
  return {static_cast<std::size_t>(i), static_cast<std::size_t>(n)};
}

std::vector<BenchRun> shard_of(const std::vector<BenchRun>& plan, const Shard& shard) {
  std::vector<BenchRun> slice;
  for (std::size_t k = shard.index - 1; k < plan.size(); k += shard.count) {
    slice.push_back(plan[k]);
  }
  return slice;
}

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  for (const std::string& part : split(text, ',')) {
    const std::size_t dash = part.find('-');
    std::uint64_t a = 0, b = 0;
    const bool ok = dash == std::string::npos
                        ? parse_u64(part, a) && (b = a, true)
                        : parse_u64(part.substr(0, dash), a) && parse_u64(part.substr(dash + 1), b);
    if (!ok || b < a || b - a > 10000) {
      throw std::invalid_argument("bench: --seeds '" + text + "': '" + part +
                                  "' is not a seed or a range a-b");
    }
    for (std::uint64_t s = a; s <= b; ++s) {
      if (std::find(seeds.begin(), seeds.end(), s) == seeds.end()) seeds.push_back(s);
    }
  }
  return seeds;
}

std::vector<double> parse_rates(const std::string& text) {
  std::vector<double> rates;
  for (const std::string& part : split(text, ',')) {
    double r = 0.0;
    const auto res = std::from_chars(part.data(), part.data() + part.size(), r);
    if (part.empty() || res.ec != std::errc() || res.ptr != part.data() + part.size() ||
        !std::isfinite(r)) {
      throw std::invalid_argument("bench: --rates '" + text + "': '" + part + "' is not a number");
    }
    if (std::find(rates.begin(), rates.end(), r) == rates.end()) rates.push_back(r);
  }
  return rates;
}

std::vector<std::string> parse_planners(const std::string& text) {
  std::vector<std::string> planners;
  const auto& known = known_planners();
  for (const std::string& part : split(text, ',')) {
    if (std::find(known.begin(), known.end(), part) == known.end()) {
      throw std::invalid_argument("bench: --planners '" + text + "': unknown planner '" + part +
                                  "' (rb5, frontier, gap)");
    }
    if (std::find(planners.begin(), planners.end(), part) == planners.end()) {
      planners.push_back(part);
    }
  }
  return planners;
}

}  // namespace rb5::bench

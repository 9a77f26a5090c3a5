// Decaying memory of failures and help requests (see failure_memory.hpp).
#include "global/failure_memory.hpp"

#include <algorithm>
#include <cmath>

namespace rb5 {

FailureMemory::FailureMemory(const GlobalConfig& config) : config_(config) {
  validate_global_config(config_);
  entries_.reserve(static_cast<std::size_t>(config_.memory_capacity));
}

void FailureMemory::record(const Vec2& place_map, FailureKind kind, int reason, double time_s) {
  if (!place_map.allFinite() || !std::isfinite(time_s)) return;
  if (entries_.size() >= static_cast<std::size_t>(config_.memory_capacity)) {
    entries_.erase(entries_.begin());
  }
  entries_.push_back({place_map, kind, reason, time_s});
}

double FailureMemory::penalty_m(const Vec2& place_map, double time_s) const {
  const double r2 = config_.memory_radius_m * config_.memory_radius_m;
  double penalty = 0.0;
  for (const FailureEntry& e : entries_) {
    // A stuck place costs the routes through it (stuck_places()), not the frontiers near it.
    if (e.kind == FailureKind::kStuckHere || (e.place_map - place_map).squaredNorm() > r2) {
      continue;
    }
    const double base =
        e.kind == FailureKind::kHelpRequested ? config_.help_penalty_m : config_.failure_penalty_m;
    const double age_s = std::max(0.0, time_s - e.time_s);
    penalty += base * std::exp2(-age_s / config_.memory_half_life_s);
  }
  return penalty;
}

double FailureMemory::failures_near(const Vec2& place_map, double time_s) const {
  const double r2 = config_.memory_radius_m * config_.memory_radius_m;
  double n = 0.0;
  for (const FailureEntry& e : entries_) {
    if (e.kind != FailureKind::kApproachFailed || (e.place_map - place_map).squaredNorm() > r2) {
      continue;
    }
    n += std::exp2(-std::max(0.0, time_s - e.time_s) / config_.memory_half_life_s);
  }
  return n;
}

bool FailureMemory::help_requested(const Vec2& place_map, int reason, double time_s) const {
  const double r2 = config_.memory_radius_m * config_.memory_radius_m;
  for (const FailureEntry& e : entries_) {
    if (e.kind == FailureKind::kHelpRequested && e.reason == reason &&
        (e.place_map - place_map).squaredNorm() <= r2 &&
        time_s - e.time_s < config_.help_repeat_after_s) {
      return true;
    }
  }
  return false;
}

bool FailureMemory::stuck_near(const Vec2& place_map, double time_s) const {
  const double r2 = config_.memory_radius_m * config_.memory_radius_m;
  for (const FailureEntry& e : entries_) {
    if (e.kind == FailureKind::kStuckHere && (e.place_map - place_map).squaredNorm() <= r2 &&
        time_s - e.time_s < config_.help_repeat_after_s) {
      return true;
    }
  }
  return false;
}

std::size_t FailureMemory::help_requests_near(const Vec2& place_map) const {
  const double r2 = config_.memory_radius_m * config_.memory_radius_m;
  std::size_t n = 0;
  for (const FailureEntry& e : entries_) {
    n += e.kind == FailureKind::kHelpRequested && (e.place_map - place_map).squaredNorm() <= r2;
  }
  return n;
}

void FailureMemory::stuck_places(double time_s, double weight,
                                 std::vector<std::pair<Vec2, double>>& out) const {
  out.clear();
  for (const FailureEntry& e : entries_) {
    if (e.kind != FailureKind::kStuckHere) continue;
    const double age_s = std::max(0.0, time_s - e.time_s);
    out.emplace_back(e.place_map, weight * std::exp2(-age_s / config_.memory_half_life_s));
  }
}

void FailureMemory::reanchor(const Pose2& correction) {
  for (FailureEntry& e : entries_) e.place_map = correction.to_parent(e.place_map);
}

}  // namespace rb5

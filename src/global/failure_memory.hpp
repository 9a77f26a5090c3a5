// What went wrong where: targets whose approach failed and places where a person had to help,
// by place (map frame) and reason. A remembered failure makes nearby frontiers cost more for a
// while, the penalty halving every half-life (explore_lite blacklists a goal for good; a door
// closed now may be open later), and a help request for the same place and reason is not
// repeated (intel_lab: 13 of 14 requests at one spot).
#pragma once

#include <cstddef>
#include <vector>

#include "common/geometry.hpp"
#include "global/global_config.hpp"

namespace rb5 {

enum class FailureKind {
  kApproachFailed,  ///< the robot set out for a target and did not get there
  kHelpRequested,   ///< the robot asked a person for help (for a place and a reason)
  /// The robot could not go on from this place (held or no progress) and asked for help there:
  /// routes through it cost more for a while (TravelCostParams::avoid_map), so that after the
  /// person drove it out it does not drive straight back (intel_lab: 13 of 14 requests at one
  /// spot).
  kStuckHere,
};

struct FailureEntry {
  Vec2 place_map = Vec2::Zero();
  FailureKind kind = FailureKind::kApproachFailed;
  int reason = 0;  ///< the caller's reason code (e.g. a StuckReason); compared for help requests
  double time_s = 0.0;
};

class FailureMemory {
 public:
  explicit FailureMemory(const GlobalConfig& config);

  /// Remembers a failure at `place_map`. Non-finite place or time: ignored (nothing to remember
  /// a place by). Past memory_capacity entries, the oldest is dropped.
  void record(const Vec2& place_map, FailureKind kind, int reason, double time_s);
  /// The extra travel cost [m] of a target at `place_map` at `time_s`: the decayed penalties
  /// of the failures within memory_radius_m.
  double penalty_m(const Vec2& place_map, double time_s) const;
  /// The decayed count of failed approaches within memory_radius_m (each 1, halving every
  /// half-life).
  double failures_near(const Vec2& place_map, double time_s) const;
  /// A help request for this place (within memory_radius_m) and reason was made less than
  /// help_repeat_after_s ago.
  bool help_requested(const Vec2& place_map, int reason, double time_s) const;
  /// The robot was stuck within memory_radius_m of `place_map` and asked for help there less
  /// than help_repeat_after_s ago (a person drove it out of that spot).
  bool stuck_near(const Vec2& place_map, double time_s) const;
  /// Help requests made so far for places within memory_radius_m, any reason.
  std::size_t help_requests_near(const Vec2& place_map) const;
  /// The kStuckHere places with their weights at `time_s` (`weight` halving every half-life)
  /// into `out` (cleared first).
  void stuck_places(double time_s, double weight, std::vector<std::pair<Vec2, double>>& out) const;
  /// SLAM corrected the map: the remembered places move with it (`correction` maps the old
  /// map frame to the new one).
  void reanchor(const Pose2& correction);

  const std::vector<FailureEntry>& entries() const { return entries_; }

 private:
  GlobalConfig config_;
  std::vector<FailureEntry> entries_;
};

}  // namespace rb5

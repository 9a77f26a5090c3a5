// The coverage truth of a run: which cells of the reachable free space the camera has seen
// (within the perception range limit, up to the first cell that blocks the robot along each
// bearing), measured from the true pose, and when each named obstacle was first seen.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/depth_camera.hpp"
#include "sim/reachable_space.hpp"
#include "sim/world.hpp"

namespace rb5::sim {

class CoverageTracker {
 public:
  CoverageTracker(const World& world, const ReachableSpace& reachable, double range_limit_m);

  /// Marks what the camera's last render() saw. Returns the indices (into World::obstacles) of
  /// the named obstacles seen for the first time in this frame.
  const std::vector<std::size_t>& observe(const DepthCamera& camera);

  /// Seen reachable free cells / reachable free cells [-].
  double coverage() const {
    return reachable_.free_cells == 0
               ? 0.0
               : static_cast<double>(seen_free_cells_) / static_cast<double>(reachable_.free_cells);
  }
  const std::vector<std::uint8_t>& seen() const { return seen_; }
  std::size_t seen_free_cells() const { return seen_free_cells_; }

 private:
  const World& world_;
  const ReachableSpace& reachable_;
  double range_limit_m_;
  std::vector<std::uint8_t> seen_;
  std::vector<std::int16_t> obstacle_id_;  ///< -1 or the index of the named obstacle in the cell
  std::vector<std::uint8_t> detected_;
  std::vector<std::size_t> newly_detected_;
  std::size_t seen_free_cells_ = 0;
};

}  // namespace rb5::sim

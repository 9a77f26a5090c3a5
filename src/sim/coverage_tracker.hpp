// The coverage truth of a run: which cells of the reachable free space the camera has seen
// (beyond the camera's near blind zone, within the perception range limit, up to the first cell
// that blocks the robot along each bearing), measured from the true pose, and when each named
// obstacle was first seen.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/robot_config.hpp"
#include "sim/depth_camera.hpp"
#include "sim/reachable_space.hpp"
#include "sim/world.hpp"

namespace rb5::sim {

/// The floor distance [m] from the camera (its point on the ground) at which the lowest image row
/// meets the floor: nearer floor is never in view.
double floor_blind_distance_m(const CameraConfig& camera);
/// What the camera sees from a robot centre for the coverage truth: the blind zone and the
/// perception range, measured from the centre (the camera sits x_m ahead of it).
ViewLimits camera_view_limits(const CameraConfig& camera, double range_limit_m);

class CoverageTracker {
 public:
  /// near_m: the camera's blind distance (floor_blind_distance_m); cells nearer are not marked.
  CoverageTracker(const World& world, const ReachableSpace& reachable, double range_limit_m,
                  double near_m = 0.0);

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
  void detect(std::size_t cell);  ///< a named obstacle in this cell is detected (first time: new)

  const World& world_;
  const ReachableSpace& reachable_;
  double range_limit_m_;
  double near_m_;
  std::vector<std::uint8_t> seen_;
  std::vector<std::int16_t> obstacle_id_;  ///< -1 or the index of the named obstacle in the cell
  std::vector<std::uint8_t> detected_;
  std::vector<std::size_t> newly_detected_;
  std::size_t seen_free_cells_ = 0;
  // The walk along each bearing bin's ray: samples every half cell (step_m_) at the ranges
  // sample_r_m_; their cells are computed for a whole ray at once (sim/ray_samples.hpp).
  double step_m_;
  std::vector<double> sample_r_m_;
  std::vector<std::int32_t> sample_ix_, sample_iy_;
};

}  // namespace rb5::sim

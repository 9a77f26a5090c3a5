// Loop closures from tf: RTAB-Map publishes map -> odom -> base_link and moves map -> odom only
// when its graph is corrected (a loop closure or a re-localisation). A change of map -> odom
// between two consecutive samples larger than a threshold is a loop closure; smaller changes are
// the small graph updates RTAB-Map makes at every node.
#pragma once
#include <optional>
#include <string>

#include "common/geometry.hpp"

namespace rb5::ros1 {

struct MapOdomJumpConfig {
  double jump_m = 0.10;    ///< translation change that counts as a closure [m; 0.001 .. 100]
  double jump_rad = 0.05;  ///< rotation change that counts as a closure [rad; 0.001 .. 3.14]
};
/// Throws std::invalid_argument naming the field out of range.
void validate(const MapOdomJumpConfig& config);

struct MapOdomJump {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
};

class MapOdomJumpDetector {
 public:
  explicit MapOdomJumpDetector(const MapOdomJumpConfig& config);
  /// The next map -> odom sample; the jump when it moved more than the thresholds since the last.
  std::optional<MapOdomJump> update(const Pose2& map_to_odom);

 private:
  MapOdomJumpConfig config_;
  std::optional<Pose2> last_;
};

std::string describe(const MapOdomJump& jump);

}  // namespace rb5::ros1

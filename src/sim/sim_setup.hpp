// The simulator's world set-up, in one place for every runner (`rb5 explore`'s sim::Simulation,
// `rb5 robot --sim`'s SimWorld, the ROS sim node): the reachable space and the coverage truth as
// this camera can see them, and the seeds of the world's noise, so that the same world and the
// same --seed mean the same run in each of them.
#pragma once

#include <cstdint>

#include "config/config.hpp"
#include "sim/collision_map.hpp"
#include "sim/coverage_tracker.hpp"
#include "sim/reachable_space.hpp"
#include "sim/world.hpp"

namespace rb5::sim {

/// What the robot can reach from the world's start and see with the camera, inside the world's
/// boundary (the denominator of coverage).
ReachableSpace reachable_space_for(const World& world, const CollisionMap& collision,
                                   const Config& core);
/// The coverage truth of `reachable`, counted from what the camera's frames show.
CoverageTracker coverage_tracker_for(const World& world, const ReachableSpace& reachable,
                                     const Config& core);

/// One run's seeds, each from the run's --seed.
struct SimSeeds {
  std::uint64_t camera = 0;   ///< depth noise
  std::uint64_t body = 0;     ///< wheel slip
  std::uint64_t pose = 0;     ///< SLAM drift
  std::uint64_t compute = 0;  ///< planning latency model
};
SimSeeds sim_seeds(std::uint64_t seed);

}  // namespace rb5::sim

#include "sim/sim_setup.hpp"

namespace rb5::sim {

ReachableSpace reachable_space_for(const World& world, const CollisionMap& collision,
                                   const Config& core) {
  return compute_reachable_space(collision, world.start_map.position(), world.boundary_map,
                                 camera_view_limits(core.camera, core.perception.range_limit_m));
}

CoverageTracker coverage_tracker_for(const World& world, const ReachableSpace& reachable,
                                     const Config& core) {
  return CoverageTracker(world, reachable, core.perception.range_limit_m,
                         floor_blind_distance_m(core.camera));
}

SimSeeds sim_seeds(std::uint64_t seed) {
  // Distinct primes: the four streams never repeat one another.
  return {seed * 7919 + 1, seed * 104729 + 2, seed * 1299709 + 3, seed * 15485863 + 4};
}

}  // namespace rb5::sim

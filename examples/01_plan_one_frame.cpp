// Example 1: one planning step on one depth frame (paper Algorithm 1, Lines 3-8).
// A synthetic D435 frame of a corridor with a box on the right goes through perception, the
// candidates of Eq. 9 and the cost of Eq. 10; prints the chosen phi.
#include <cstdio>
#include <vector>

#include "config/config.hpp"
#include "perception/perception.hpp"
#include "perception/synthetic_scene.hpp"
#include "planning/candidate_planner.hpp"

int main() {
  const rb5::Config config;  // the SPEC's defaults

  // Input: a 640 x 480 uint16 depth image, exactly as a D435 delivers it.
  rb5::SyntheticScene scene = rb5::SyntheticScene::corridor(1.2, 12.0, 1.0);
  scene.boxes.push_back({rb5::Vec3(2.0, -1.2, 0.0), rb5::Vec3(2.5, -0.7, 0.5)});
  std::vector<std::uint16_t> depth;
  rb5::render_depth(scene, config.camera, depth);

  // Stage 1: perception -> Scan (obstacles O_i, V_t, free-space profile) in base_link.
  rb5::Perception perception(config.perception, config.camera, config.robot);
  const rb5::Scan& scan = perception.update(rb5::depth_view(depth, config.camera));

  // Stages 2-3: candidates and Eq. 10, for the robot at the map origin.
  rb5::CandidatePlanner planner(config.robot, config.planning);
  const rb5::Pose2 pose_map{0.0, 0.0, 0.0};
  const rb5::PlanResult& plan = planner.update(scan, pose_map);

  std::printf("%zu obstacles, %zu candidates, stuck: %s\n", scan.obstacles.size(),
              plan.candidates.size(), plan.stuck ? "yes" : "no");
  if (!plan.stuck) {
    const rb5::Candidate& c = plan.candidates[plan.chosen_index];
    std::printf("chosen: end (%.2f, %.2f) m in base_link, bearing %.1f deg, run of %zu feasible\n",
                c.end_base.x(), c.end_base.y(), rb5::rad_to_deg(c.bearing_rad),
                plan.run_end - plan.run_begin);
  }
  return 0;
}

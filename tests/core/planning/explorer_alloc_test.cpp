// The per-frame (update) and per-tick (control) paths allocate nothing in steady state.
// Own executable: it replaces the global operator new to count allocations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <new>

#include "common/allocation_counter.hpp"
#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "synthetic_scan.hpp"

namespace rb5 {
namespace {

TEST(ExplorerAllocation, SteadyStateUpdateAndControlAllocateNothing) {
  const Config config;
  Explorer explorer(config);
  const std::vector<test::Segment> walls{{{-5, 1.2}, {200, 1.2}}, {{-5, -1.2}, {200, -1.2}}};
  // Scans prepared up front (the test helper allocates); the robot drives along the corridor.
  std::vector<Scan> scans;
  std::vector<Pose2> poses;
  for (int i = 0; i < 40; ++i) {
    poses.push_back(Pose2{0.25 * i, 0.0, 0.0});
    scans.push_back(test::make_scan(walls, poses.back()));
  }
  double t = 0.0;
  long during = 0;
  for (int i = 0; i < 40; ++i) {
    const long before = rb5::allocation_count();
    explorer.update(scans[static_cast<std::size_t>(i)], poses[static_cast<std::size_t>(i)], t);
    for (int k = 0; k < 10; ++k) {
      explorer.control(poses[static_cast<std::size_t>(i)], t + 0.05 * k);
    }
    if (i >= 5) during += rb5::allocation_count() - before;  // after warm-up
    t += 0.5;
  }
  EXPECT_EQ(explorer.state(), ExplorerState::kExploring);
  EXPECT_EQ(during, 0) << "allocations in 35 planning steps and 350 control ticks";
  // Frames stop (the stale-frame ramp and stop), the pose ages, the pose is not finite.
  const long before_stale = rb5::allocation_count();
  for (int k = 0; k < 40; ++k) explorer.control(poses.back(), t + 0.05 * k);
  explorer.control(poses.back(), t - 5.0, t + 2.0);
  explorer.control(Pose2{std::nan(""), 0.0, 0.0}, t + 2.05);
  EXPECT_EQ(explorer.last_control().freshness, 0.0);
  EXPECT_EQ(rb5::allocation_count() - before_stale, 0) << "allocations in stale control ticks";
}

}  // namespace
}  // namespace rb5

// Candidates (Eq. 9) and the cost of Eq. 10 on synthetic scans.
#include "planning/candidate_planner.hpp"

#include <gtest/gtest.h>

#include <random>

#include "path/path_factory.hpp"
#include "synthetic_scan.hpp"

namespace rb5 {
namespace {

using test::Segment;

double chosen_bearing(const PlanResult& r) {
  return r.candidates[r.chosen_index].bearing_rad;
}

TEST(CandidatePlanner, OpenSpaceGivesTheStraightLine) {
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const Pose2 pose{1.0, 2.0, 0.3};
  const PlanResult& r = planner.update(test::make_scan({}, pose), pose);
  ASSERT_FALSE(r.stuck);
  EXPECT_TRUE(r.straight);
  const auto* line = std::get_if<LinePath>(&r.phi);
  ASSERT_NE(line, nullptr);
  EXPECT_NEAR(line->heading_rad, 0.3, 1e-12);
  EXPECT_NEAR(path_value(r.phi, pose.position()), 0.0, 1e-12);
}

TEST(CandidatePlanner, StraightCorridorGivesTheStraightLine) {
  // Corridor 2.4 m wide along +x, robot centred.
  const std::vector<Segment> walls{{{-5, 1.2}, {30, 1.2}}, {{-5, -1.2}, {30, -1.2}}};
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const PlanResult& r = planner.update(test::make_scan(walls, Pose2{}), Pose2{});
  ASSERT_FALSE(r.stuck);
  EXPECT_TRUE(r.straight);
  // Candidates towards the walls are rejected.
  EXPECT_FALSE(r.candidates.front().feasible());
  EXPECT_FALSE(r.candidates.back().feasible());
}

TEST(CandidatePlanner, WallAheadIsStuck) {
  const std::vector<Segment> walls{{{1.0, -5}, {1.0, 5}}};
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const PlanResult& r = planner.update(test::make_scan(walls, Pose2{}), Pose2{});
  EXPECT_TRUE(r.stuck);
  for (const Candidate& c : r.candidates) EXPECT_FALSE(c.feasible());
}

TEST(CandidatePlanner, BlindFrameIsNotFree) {
  test::SyntheticCamera cam;
  cam.blind = true;
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const PlanResult& r = planner.update(test::make_scan({}, Pose2{}, cam), Pose2{});
  EXPECT_TRUE(r.stuck);
  bool any_unobserved = false;
  for (const Candidate& c : r.candidates) {
    any_unobserved = any_unobserved || c.infeasible == Infeasibility::kUnobserved;
  }
  EXPECT_TRUE(any_unobserved);
}

TEST(CandidatePlanner, AvoidsAnObstacleThroughTheWiderSide) {
  // A 0.6 m box 1.8 m ahead, slightly right of centre: more room on the left.
  const std::vector<Segment> walls = test::box(1.8, -0.5, 2.2, 0.1);
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const PlanResult& r = planner.update(test::make_scan(walls, Pose2{}), Pose2{});
  ASSERT_FALSE(r.stuck);
  EXPECT_FALSE(r.straight);
  EXPECT_GT(chosen_bearing(r), 0.1);
  EXPECT_TRUE(std::holds_alternative<CubicPath>(r.phi));
}

TEST(CandidatePlanner, CandidatesStartAtTheRobotTangentAndEndAtTheirEndPoint) {
  const Pose2 pose{-2.0, 3.0, 1.1};
  const std::vector<Segment> walls{{pose.to_parent({2.0, -3.0}), pose.to_parent({2.0, -0.3})}};
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const PlanResult& r = planner.update(test::make_scan(walls, pose), pose);
  int checked = 0;
  for (const Candidate& c : r.candidates) {
    if (c.infeasible == Infeasibility::kTooShort || c.infeasible == Infeasibility::kBehind)
      continue;
    EXPECT_NEAR(path_value(c.path, pose.position()), 0.0, 1e-12);
    EXPECT_NEAR(path_gradient(c.path, pose.position()).dot(pose.heading()), 0.0, 1e-12);
    EXPECT_NEAR(path_value(c.path, pose.to_parent(c.end_base)), 0.0, 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

// Property: over random obstacle fields, the chosen phi never comes within the half width of an
// obstacle point, and it is the middle of the largest contiguous feasible run.
TEST(CandidatePlanner, ChosenCandidateIsClearAndInTheMiddleOfTheLargestRun) {
  RobotConfig robot;
  PlanningConfig config;
  CandidatePlanner planner(robot, config);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ux(0.8, 3.2), uy(-2.5, 2.5), us(0.1, 0.6);
  int planned = 0, stuck = 0;
  for (int field = 0; field < 300; ++field) {
    std::vector<Segment> walls;
    const int n = 1 + static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) {
      const double x = ux(rng), y = uy(rng), s = us(rng);
      const auto b = test::box(x, y, x + s, y + s);
      walls.insert(walls.end(), b.begin(), b.end());
    }
    const Scan scan = test::make_scan(walls, Pose2{});
    const PlanResult& r = planner.update(scan, Pose2{});
    if (r.stuck) {
      ++stuck;
      continue;
    }
    ++planned;
    // Clear: sample the chosen phi's curve from the robot to its end point.
    const Candidate& c = r.candidates[r.chosen_index];
    const double x_end = c.end_base.x();
    for (int i = 0; i <= 200; ++i) {
      const double x = x_end * i / 200.0;
      Vec2 q(x, 0.0);
      if (const auto* k = std::get_if<CubicPath>(&r.phi)) q.y() = (k->a * x + k->b) * x * x;
      for (const ScanPoint& o : scan.points) {
        ASSERT_GE((o.point_base - q).norm(), robot.half_width_m()) << "field " << field;
      }
    }
    // Middle of the largest run, recomputed here (frontier-reaching ones unless none is).
    bool any_frontier = false;
    for (const Candidate& k : r.candidates) any_frontier |= k.feasible() && k.reaches_frontier;
    ASSERT_EQ(r.fallback, !any_frontier);
    const auto ok = [&](const Candidate& k) {
      return k.feasible() && (k.reaches_frontier || !any_frontier);
    };
    std::size_t best = 0, best_begin = 0;
    for (std::size_t i = 0; i < r.candidates.size();) {
      if (!ok(r.candidates[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < r.candidates.size() && ok(r.candidates[j])) ++j;
      if (j - i > best) best = j - i, best_begin = i;
      i = j;
    }
    ASSERT_EQ(r.run_end - r.run_begin, best) << "field " << field;
    const std::size_t lo = r.run_begin + (best - 1) / 2, hi = r.run_begin + best / 2;
    EXPECT_TRUE(r.chosen_index == lo || r.chosen_index == hi) << "field " << field;
    (void)best_begin;
  }
  // The fields are varied enough to exercise both outcomes.
  EXPECT_GT(planned, 100);
  EXPECT_GT(stuck, 0);
}

// The obstacle test looks only at points near each sample in x (candidate_planner.hpp): a point
// just inside the clearance, straight behind the robot, is near only the first sample of every
// candidate (the robot centre), and must still block them all.
TEST(CandidatePlanner, APointJustInsideTheClearanceAtTheXWindowsEdgeBlocks) {
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const Scan scan = test::make_scan({}, Pose2{});
  const double r = planner.clearance_m();
  for (const double factor : {1.0 - 1e-9, 1.0 + 1e-9}) {
    const std::vector<Vec2> memory{{-r * factor, 0.0}};
    const PlanResult& result = planner.update(scan, Pose2{}, memory);
    ASSERT_FALSE(result.candidates.empty());
    for (const Candidate& c : result.candidates) {
      if (c.infeasible == Infeasibility::kTooShort || c.infeasible == Infeasibility::kBehind ||
          c.infeasible == Infeasibility::kTooCurved) {
        continue;  // decided before any sample is looked at
      }
      if (factor < 1.0) {
        EXPECT_EQ(c.infeasible, Infeasibility::kObstacle) << "bearing " << c.bearing_rad;
      } else {
        EXPECT_NE(c.infeasible, Infeasibility::kObstacle) << "bearing " << c.bearing_rad;
      }
    }
  }
}

// Against the plain rule, on random clutter: a candidate is blocked by an obstacle exactly when
// one of its samples (the same samples: sample_step_m apart in x) is nearer than the clearance to
// a point; a feasible one has none.
TEST(CandidatePlanner, ObstacleVerdictsMatchTheAllPointsRule) {
  const PlanningConfig config;
  CandidatePlanner planner(RobotConfig{}, config);
  const double r2 = planner.clearance_m() * planner.clearance_m();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.5, 3.5), uy(-2.5, 2.5);
  const Scan scan = test::make_scan({}, Pose2{});
  int blocked = 0, feasible = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec2> memory(static_cast<std::size_t>(1 + trial % 10));
    for (Vec2& p : memory) p = {ux(rng), uy(rng)};
    const PlanResult& result = planner.update(scan, Pose2{}, memory);
    for (const Candidate& c : result.candidates) {
      if (c.infeasible != Infeasibility::kNone && c.infeasible != Infeasibility::kObstacle) {
        continue;  // stopped by another rule first: what follows was not looked at
      }
      const CubicPath& k = c.path;
      const int steps = std::max(1, static_cast<int>(std::ceil(k.x_end_m / config.sample_step_m)));
      bool near = false;
      for (int i = 0; i <= steps && !near; ++i) {
        const double x = k.x_end_m * i / steps;
        const Vec2 q(x, ((k.a * x + k.b) * x + k.c) * x + k.d);
        for (const Vec2& p : memory) near = near || (p - q).squaredNorm() < r2;
      }
      if (c.feasible()) {
        EXPECT_FALSE(near) << "trial " << trial << ", bearing " << c.bearing_rad;
        ++feasible;
      } else {
        EXPECT_TRUE(near) << "trial " << trial << ", bearing " << c.bearing_rad;
        ++blocked;
      }
    }
  }
  // The clutter is varied enough for both verdicts.
  EXPECT_GT(blocked, 100);
  EXPECT_GT(feasible, 100);
}

TEST(CandidatePlanner, BadInputGivesClearErrors) {
  CandidatePlanner planner(RobotConfig{}, PlanningConfig{});
  const Scan scan = test::make_scan({}, Pose2{});
  EXPECT_THROW(planner.update(scan, Pose2{std::nan(""), 0, 0}), std::invalid_argument);
  PlanningConfig bad;
  bad.safety_margin_m = -0.1;
  try {
    CandidatePlanner p(RobotConfig{}, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planning.safety_margin_m"), std::string::npos);
  }
  Scan broken = scan;
  broken.free_space.observed.pop_back();
  EXPECT_THROW(planner.update(broken, Pose2{}), std::invalid_argument);
}

}  // namespace
}  // namespace rb5

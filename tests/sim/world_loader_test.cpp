// rb5 world files: shapes, heights, start, boundary, errors; the shipped worlds.
#include "sim/world_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "planning/planning_config.hpp"
#include "sim/collision_map.hpp"
#include "sim/reachable_space.hpp"
#include "sim_scenes.hpp"
#include "test_files.hpp"

namespace rb5::sim {
namespace {

using testing::TempDir;

const char* kSmallWorld = R"(rb5_world: 1
name: small
resolution_m: 0.05
start: {x_m: 1.0, y_m: 1.0, yaw_deg: 0}
boundary: [[0, 0], [6, 0], [6, 3], [0, 3]]
goal: {x_m: 5, y_m: 1.5, radius_m: 0.5}
walls:
  - polyline: [[0, 0], [6, 0], [6, 3], [0, 3]]
    closed: true
    thickness_m: 0.2
obstacles:
  - name: crate
    box: {centre: [3.0, 2.0], size: [0.4, 0.4]}
    height_m: 0.5
  - name: cable
    box: {centre: [4.0, 1.5], size: [0.2, 2.6]}
    height_m: 0.05
  - name: bin
    circle: {centre: [5.0, 2.5], radius_m: 0.2}
    height_m: 0.9
)";

TEST(WorldLoader, ShapesBecomeHeights) {
  TempDir dir;
  const World w = load_world(dir.write("w.yaml", kSmallWorld));
  EXPECT_EQ(w.name, "small");
  EXPECT_FLOAT_EQ(w.grid.at(Vec2(3.0, 2.0)), 0.5f);   // crate
  EXPECT_FLOAT_EQ(w.grid.at(Vec2(4.0, 1.0)), 0.05f);  // cable
  EXPECT_FLOAT_EQ(w.grid.at(Vec2(5.0, 2.5)), 0.9f);   // bin
  EXPECT_FLOAT_EQ(w.grid.at(Vec2(3.0, 0.05)), 2.5f);  // wall, default height
  EXPECT_FLOAT_EQ(w.grid.at(Vec2(2.0, 1.0)), 0.0f);   // floor
  ASSERT_EQ(w.obstacles.size(), 3u);
  EXPECT_EQ(w.obstacles[0].name, "crate");
  ASSERT_TRUE(w.goal.has_value());
  EXPECT_EQ(w.boundary_map.size(), 4u);
  EXPECT_NEAR(w.start_map.x_m, 1.0, 1e-12);
  // The cable is lower than the clearance: it does not block; the crate does.
  const CollisionMap c(w.grid, RobotConfig{});
  EXPECT_FALSE(c.collides({4.0, 1.5, 0.0}));
  EXPECT_TRUE(c.collides({3.0, 1.7, 0.0}));
}

TEST(WorldLoader, ErrorsNameTheFileAndTheProblem) {
  TempDir dir;
  const auto expect_error = [&](const std::string& name, const std::string& text,
                                const std::string& what) {
    const std::string path = dir.write(name, text);
    try {
      load_world(path);
      FAIL() << "no error for " << name;
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string s = kSmallWorld;
  expect_error("unknown.yaml", s + "colour: red\n", "unknown key 'colour'");
  std::string inside = s;
  inside.replace(inside.find("x_m: 1.0, y_m: 1.0"), 18, "x_m: 3.0, y_m: 2.0");
  expect_error("inside.yaml", inside, "inside a wall or obstacle");
  std::string overlap = s;
  overlap.replace(overlap.find("x_m: 1.0, y_m: 1.0"), 18, "x_m: 0.4, y_m: 1.0");
  expect_error("overlap.yaml", overlap, "footprint overlaps");
  std::string res = s;
  res.replace(res.find("resolution_m: 0.05"), 18, "resolution_m: 0.0");
  expect_error("res.yaml", res, "bad resolution");
  std::string no_height = s;
  no_height.replace(no_height.find("    height_m: 0.5\n"), 18, "");
  expect_error("noheight.yaml", no_height, "an obstacle needs height_m");
  std::string two = s;
  two.replace(two.find("    box: {centre: [3.0"), 4, "    polygon: [[0,0],[1,0],[1,1]]\n    ");
  expect_error("two.yaml", two, "exactly one of");
  expect_error("nostart.yaml", "rb5_world: 1\nwalls:\n  - circle: {centre: [0, 0], radius_m: 1}\n",
               "start: missing");
  expect_error("neither.yaml", "walls: []\n", "neither an rb5 world");
  expect_error("bad_number.yaml",
               "rb5_world: 1\nstart: {x_m: one, y_m: 0}\nwalls:\n  - circle: {centre: [5, 5], "
               "radius_m: 1}\n",
               "start.x_m");
}

TEST(WorldLoader, ShippedWorlds) {
  const std::string dir = std::string(RB5_SOURCE_DIR) + "/worlds/";
  const RobotConfig robot;
  const World loop = load_world(dir + "hallway-loop.yaml");
  const CollisionMap loop_c(loop.grid, robot);
  const ReachableSpace loop_r = compute_reachable_space(loop_c, loop.start_map.position());
  // Four corridors, 2.0 m clear, about 80 m of centre line: about 160 m^2 of floor.
  const double loop_area = static_cast<double>(loop_r.free_cells) * 0.05 * 0.05;
  EXPECT_GT(loop_area, 140.0);
  EXPECT_LT(loop_area, 175.0);
  EXPECT_FALSE(loop.boundary_map.empty());

  const World tunnel = load_world(dir + "hallway-tunnel.yaml");
  ASSERT_TRUE(tunnel.goal.has_value());
  const CollisionMap tc(tunnel.grid, robot);
  const ReachableSpace tr = compute_reachable_space(tc, tunnel.start_map.position());
  // The far end is reachable by the footprint (through the constriction) ...
  const GridIndex g = tunnel.grid.cell_of(tunnel.goal->centre_map);
  EXPECT_TRUE(tr.centre[tunnel.grid.index(g.ix, g.iy)]);
  // ... and the constriction is wider than the robot but narrower than the planner needs.
  int free_cells = 0;
  for (double x = 25.025; x < 27.2; x += 0.05) {
    const GridIndex c = tunnel.grid.cell_of(Vec2(x, 25.4));
    free_cells += tc.blocked(c.ix, c.iy) ? 0 : 1;
  }
  const double passage_m = free_cells * tunnel.grid.resolution_m;
  const PlanningConfig planning;
  EXPECT_NEAR(passage_m, 0.90, 1e-9);
  EXPECT_GT(passage_m, robot.width_m);
  EXPECT_LT(passage_m, robot.width_m + 2.0 * planning.safety_margin_m);
  EXPECT_FALSE(tc.collides({26.1, 25.4, 1.5708}));
  // The wheel (0.42 m wide, 0.5 m high) blocks; the cable protector does not.
  EXPECT_GT(tunnel.grid.at(Vec2(8.0, 1.8)), 0.19f);
  EXPECT_LT(tunnel.grid.at(Vec2(15.0, 1.1)), 0.19f);
}

TEST(WorldLoader, DistanceTransformIsEuclidean) {
  std::vector<std::uint8_t> mask(50 * 40, 0);
  mask[static_cast<std::size_t>(10 * 50 + 20)] = 1;  // (20, 10)
  const std::vector<float> d = distance_to_mask_m(mask, 50, 40, 0.1);
  EXPECT_FLOAT_EQ(d[static_cast<std::size_t>(10 * 50 + 20)], 0.0f);
  EXPECT_NEAR(d[static_cast<std::size_t>(14 * 50 + 23)], 0.5, 1e-5);  // 3-4-5 triangle
  EXPECT_NEAR(d[static_cast<std::size_t>(0 * 50 + 0)], 0.1 * std::hypot(20.0, 10.0), 1e-5);
}

// A corridor 2 m wide running north: the automatic start faces along it, not (as it did, east
// first) into the side wall 1 m away, where a robot that may not turn into unseen ground can
// neither turn nor drive.
TEST(WorldLoader, TheAutomaticStartFacesTheOpenWay) {
  World world;
  world.grid = testing::empty_grid(0.0, 0.0, 3.0, 12.0);
  testing::add_box(world.grid, 0.0, 0.0, 0.5, 12.0, 2.5);
  testing::add_box(world.grid, 2.5, 0.0, 3.0, 12.0, 2.5);
  const RobotConfig robot;
  const Pose2 start = automatic_start(world, robot);
  EXPECT_NEAR(std::abs(start.yaw_rad), std::numbers::pi / 2.0, 1e-9);
  const CollisionMap collision(world.grid, robot);
  EXPECT_FALSE(collision.collides(start));
}

}  // namespace
}  // namespace rb5::sim

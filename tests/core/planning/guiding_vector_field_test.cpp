// Guiding vector field (Eq. 4) and controller: a unicycle following the field from random starts
// converges to phi = 0 and then travels the chosen way; the field is tangent on the path.
#include "control/guiding_vector_field.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/path_controller.hpp"
#include "path/path_factory.hpp"

namespace rb5 {
namespace {

struct Case {
  const char* name;
  PathFunction phi;
  Pose2 reference;  ///< a pose on the path, heading the way to travel
};

std::vector<Case> cases() {
  return {
      {"line", LinePath{{1.0, 2.0}, 0.5}, Pose2{1.0, 2.0, 0.5}},
      {"circle", CirclePath{{0.0, 0.0}, 3.0}, Pose2{3.0, 0.0, std::numbers::pi / 2}},
      {"circle_cw", CirclePath{{0.0, 0.0}, 4.0}, Pose2{4.0, 0.0, -std::numbers::pi / 2}},
      {"cubic_left", make_cubic(Pose2{0, 0, 0.3}, {2.5, 1.0}, 0.4), Pose2{0, 0, 0.3}},
      {"cubic_right", make_cubic(Pose2{2, -1, -1.0}, {2.0, -1.2}, -0.6), Pose2{2, -1, -1.0}},
      {"cubic_sharp", make_cubic(Pose2{0, 0, 0}, {1.5, 1.2}, 0.8), Pose2{0, 0, 0}},
  };
}

/// Progress along the path the way the field runs: signed arc-like coordinate.
double progress(const Case& c, const Vec2& p) {
  if (const auto* circle = std::get_if<CirclePath>(&c.phi)) {
    const Vec2 r = p - circle->centre_map;
    return std::atan2(r.y(), r.x());  // unwrapped by the caller
  }
  return (p - c.reference.position()).dot(c.reference.heading());
}

TEST(GuidingVectorField, TangentOnThePathAndDirectionSign) {
  for (const Case& c : cases()) {
    const Vec2 p = c.reference.position();
    ASSERT_NEAR(path_value(c.phi, p), 0.0, 1e-9) << c.name;
    const double s = choose_direction_sign(c.phi, p, c.reference.heading());
    const Vec2 field = guiding_vector(c.phi, p, s, 0.4);
    EXPECT_NEAR(field.dot(path_gradient(c.phi, p)), 0.0, 1e-9) << c.name;
    EXPECT_GT(field.normalized().dot(c.reference.heading()), 0.999) << c.name;
  }
  // The paper's E is the rotation [[0, 1], [-1, 0]]: for the line along +x, s = +1 runs along +x;
  // for a cubic (phi = y(x) - y) s = -1 runs along +x.
  EXPECT_EQ(choose_direction_sign(LinePath{}, {0, 0}, {1, 0}), 1.0);
  EXPECT_EQ(choose_direction_sign(make_cubic(Pose2{}, {2, 0.5}, 0.2), {0, 0}, {1, 0}), -1.0);
}

TEST(GuidingVectorField, FieldPointsTowardsThePath) {
  const LinePath line{{0, 0}, 0};
  // Left of the line (phi > 0) the convergence part points to -y; right of it to +y.
  EXPECT_LT(guiding_vector(line, {0, 2}, 1.0, 0.1).y(), 0.0);
  EXPECT_GT(guiding_vector(line, {0, -2}, 1.0, 0.1).y(), 0.0);
}

TEST(GuidingVectorField, UnicycleConvergesFromRandomStartsAndTravelsTheChosenWay) {
  RobotConfig robot;
  ControlConfig config;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> offset(-1.5, 1.5), yaw(-3.1, 3.1);
  const double dt = 0.05;
  for (const Case& c : cases()) {
    for (int start = 0; start < 20; ++start) {
      PathController controller(robot, config);
      // Random start around the reference pose, any heading.
      Pose2 pose{c.reference.x_m + offset(rng), c.reference.y_m + offset(rng), yaw(rng)};
      controller.set_path(c.phi, c.reference.position(), c.reference.heading());
      // 300 s of simulated driving; the last 20 s must all be within 5 cm of the path.
      constexpr int kSteps = 6000, kWindow = 400;
      double last_progress = progress(c, pose.position()), unwrapped = 0.0, at_window = 0.0;
      double worst_in_window = 0.0;
      for (int step = 0; step < kSteps; ++step) {
        const WheelCommand cmd = controller.update({pose, dt}).command;
        ASSERT_LE(std::abs(cmd.angular_radps), robot.max_turn_rate_radps + 1e-12);
        ASSERT_LE(std::abs(cmd.linear_mps), robot.max_speed_mps + 1e-12);
        pose.x_m += cmd.linear_mps * std::cos(pose.yaw_rad) * dt;
        pose.y_m += cmd.linear_mps * std::sin(pose.yaw_rad) * dt;
        pose.yaw_rad = wrap_angle(pose.yaw_rad + cmd.angular_radps * dt);
        const double pr = progress(c, pose.position());
        unwrapped += std::holds_alternative<CirclePath>(c.phi) ? wrap_angle(pr - last_progress)
                                                               : pr - last_progress;
        last_progress = pr;
        if (step == kSteps - kWindow) at_window = unwrapped;
        if (step >= kSteps - kWindow) {
          worst_in_window = std::max(worst_in_window, std::abs(path_value(c.phi, pose.position())));
        }
      }
      EXPECT_LT(worst_in_window, 0.05) << c.name << " start " << start;
      // ... moving the way s says, along the path.
      const Vec2 p = pose.position();
      const Vec2 tangent =
          controller.direction_sign() * (gvf_rotation() * path_gradient(c.phi, p)).normalized();
      EXPECT_GT(tangent.dot(pose.heading()), 0.95) << c.name << " start " << start;
      const double travelled = unwrapped - at_window;
      if (const auto* circle = std::get_if<CirclePath>(&c.phi)) {
        const Vec2 r = c.reference.position() - circle->centre_map;
        const double ccw = Vec2(-r.y(), r.x()).dot(c.reference.heading()) > 0 ? 1.0 : -1.0;
        EXPECT_GT(travelled * ccw * circle->radius_m, 0.5 * 0.5 * 20.0) << c.name << " " << start;
      } else {
        EXPECT_GT(travelled, 0.5 * 0.5 * 20.0) << c.name << " start " << start;
      }
    }
  }
}

TEST(PathController, KeChosenByCurvature) {
  PathController controller(RobotConfig{}, ControlConfig{});
  controller.set_path(LinePath{}, {0, 0}, {1, 0});
  EXPECT_DOUBLE_EQ(controller.k_e(), 0.05);
  controller.set_path(CirclePath{{0, 0}, 5.0}, {5, 0}, {0, 1});  // 0.2 1/m
  EXPECT_DOUBLE_EQ(controller.k_e(), 0.1);
  controller.set_path(CirclePath{{0, 0}, 1.0}, {1, 0}, {0, 1});  // 1 1/m
  EXPECT_DOUBLE_EQ(controller.k_e(), 0.4);
}

TEST(PathController, SpeedDropsWithObstacleAndHeadingError) {
  RobotConfig robot;
  PathController controller(robot, ControlConfig{});
  controller.set_path(LinePath{}, {0, 0}, {1, 0});
  EXPECT_NEAR(controller.update({Pose2{}, 0.05}).command.linear_mps, 0.5, 1e-9);
  EXPECT_EQ(controller.update({Pose2{}, 0.05, 0.39}).command.linear_mps, 0.0);  // stop < 0.4 m
  const double slow = controller.update({Pose2{}, 0.05, 0.8}).command.linear_mps;
  EXPECT_GT(slow, 0.0);
  EXPECT_LT(slow, 0.5);
  PathController turned(robot, ControlConfig{});
  turned.set_path(LinePath{}, {0, 0}, {1, 0});
  const WheelCommand cmd = turned.update({Pose2{0, 0, 2.0}, 0.05}).command;
  EXPECT_EQ(cmd.linear_mps, 0.0);  // heading error beyond heading_stop_rad: turn in place
  EXPECT_LT(cmd.angular_radps, 0.0);
  EXPECT_THROW(turned.update({Pose2{std::nan(""), 0, 0}, 0.05}), std::invalid_argument);
}

TEST(PathController, SkidSteerSaturation) {
  RobotConfig robot;
  const WheelCommand c = saturate_skid_steer({0.5, 2.0}, robot, 0.6);
  EXPECT_DOUBLE_EQ(c.angular_radps, 0.8);
  EXPECT_NEAR(c.linear_mps, 0.5 - 0.8 * 0.3, 1e-12);
}

TEST(PathController, BadConfigNamesTheField) {
  ControlConfig c;
  c.k_e_normal = -1.0;
  try {
    PathController controller(RobotConfig{}, c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control.k_e_normal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rb5

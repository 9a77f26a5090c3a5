// Path functions: analytic gradient and Hessian against finite differences; Eq. 9 constraints.
#include "path/path_function.hpp"

#include <gtest/gtest.h>

#include <random>

#include "path/path_factory.hpp"

namespace rb5 {
namespace {

std::vector<PathFunction> sample_paths() {
  return {LinePath{{1.0, -2.0}, 0.7}, CirclePath{{-1.0, 0.5}, 2.5},
          make_cubic(Pose2{0.5, 1.0, 0.4}, {2.5, 1.2}, 0.48),
          make_cubic(Pose2{-3.0, 2.0, -2.0}, {1.8, -1.0}, 0.0),
          make_cubic(Pose2{0.0, 0.0, 3.0}, {3.0, 0.3}, -0.2)};
}

TEST(PathFunction, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  const double h = 1e-5;
  for (const PathFunction& phi : sample_paths()) {
    for (int i = 0; i < 200; ++i) {
      const Vec2 p(u(rng), u(rng));
      const Vec2 g = path_gradient(phi, p);
      const Mat2 hs = path_hessian(phi, p);
      for (int axis = 0; axis < 2; ++axis) {
        Vec2 dp = Vec2::Zero();
        dp[axis] = h;
        const double fd = (path_value(phi, p + dp) - path_value(phi, p - dp)) / (2 * h);
        EXPECT_NEAR(g[axis], fd, 1e-5) << "point " << p.transpose() << " axis " << axis;
        const Vec2 fd_h = (path_gradient(phi, p + dp) - path_gradient(phi, p - dp)) / (2 * h);
        // The cubic's y'' jumps at its ends (C1 continuation): skip points right at a kink.
        if (const auto* k = std::get_if<CubicPath>(&phi)) {
          const double x = k->origin_map.to_child(p).x();
          if (std::abs(x) < 1e-3 || std::abs(x - k->x_end_m) < 1e-3) continue;
        }
        EXPECT_NEAR(hs(0, axis), fd_h[0], 1e-4);
        EXPECT_NEAR(hs(1, axis), fd_h[1], 1e-4);
      }
    }
  }
}

TEST(PathFunction, LineAndCircleValuesAreSignedDistances) {
  const LinePath line{{0.0, 0.0}, 0.0};
  EXPECT_DOUBLE_EQ(path_value(line, {3.0, 2.0}), 2.0);  // positive to the left
  EXPECT_DOUBLE_EQ(path_value(line, {-1.0, -0.5}), -0.5);
  const CirclePath circle{{1.0, 1.0}, 2.0};
  EXPECT_NEAR(path_value(circle, {3.0, 1.0}), 0.0, 1e-12);
  EXPECT_NEAR(path_value(circle, {3.1, 1.0}), 0.1, 0.01);
}

TEST(PathFunction, CubicMeetsStartTangentAndEndConstraints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Pose2 origin{5 * u(rng), 5 * u(rng), 3 * u(rng)};
    const Vec2 end(1.0 + 2.0 * (u(rng) + 1.0), 2.0 * u(rng));
    const double slope = u(rng);
    const CubicPath k = make_cubic(origin, end, slope);
    EXPECT_EQ(k.c, 0.0);
    EXPECT_EQ(k.d, 0.0);
    // Through the robot, tangent to its heading: phi = 0 there and grad phi perpendicular to it.
    EXPECT_NEAR(path_value(k, origin.position()), 0.0, 1e-12);
    EXPECT_NEAR(path_gradient(k, origin.position()).dot(origin.heading()), 0.0, 1e-12);
    // Through the end point (given in the origin frame, evaluated in map).
    const Vec2 end_map = origin.to_parent(end);
    EXPECT_NEAR(path_value(k, end_map), 0.0, 1e-9);
    // End slope = the free degree of freedom: tangent direction (1, slope) in the origin frame.
    const Vec2 g_local = origin.to_child(origin.position() + path_gradient(k, end_map));
    EXPECT_NEAR(g_local.x(), slope, 1e-9);
    EXPECT_NEAR(g_local.y(), -1.0, 1e-9);
  }
}

TEST(PathFunction, CubicContinuesAsTangentLinesBeyondItsEnds) {
  const CubicPath k = make_cubic(Pose2{}, {2.0, 1.0}, 0.5);
  // Behind the robot: the heading line y = 0.
  EXPECT_NEAR(path_value(k, {-3.0, 0.0}), 0.0, 1e-12);
  // Beyond the end: the line through (2, 1) with slope 0.5.
  EXPECT_NEAR(path_value(k, {4.0, 2.0}), 0.0, 1e-12);
  EXPECT_TRUE(path_hessian(k, {4.0, 2.0}).isZero());
}

TEST(PathFunction, BadCubicInputThrows) {
  EXPECT_THROW(make_cubic(Pose2{}, {0.0, 1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(make_cubic(Pose2{}, {-1.0, 1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(make_cubic(Pose2{std::nan(""), 0.0, 0.0}, {1.0, 1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(make_line(Vec2{1.0, 1.0}, Vec2{1.0, 1.0}), std::invalid_argument);
}

TEST(PathFunction, Curvature) {
  EXPECT_DOUBLE_EQ(max_path_curvature(LinePath{}), 0.0);
  EXPECT_DOUBLE_EQ(max_path_curvature(CirclePath{{0, 0}, 2.0}), 0.5);
  EXPECT_NEAR(path_curvature(CirclePath{{0, 0}, 2.0}, {2.0, 0.0}), 0.5, 1e-12);
  const CubicPath k = make_cubic(Pose2{}, {2.0, 1.0}, 0.5);
  // At the origin y' = 0, y'' = 2b.
  EXPECT_NEAR(path_curvature(k, {0.0, 0.0}), std::abs(2 * k.b), 1e-12);
  EXPECT_GE(max_path_curvature(k), std::abs(2 * k.b));
}

}  // namespace
}  // namespace rb5

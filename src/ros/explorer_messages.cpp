#include "ros/explorer_messages.hpp"

#include <cmath>
#include <cstdio>

#include "ros/tf_conversion.hpp"

namespace rb5::ros1 {
namespace {

constexpr double kPathDrawLengthM = 6.0;  // how much of an unbounded line/tangent to draw
constexpr int kPathDrawPoints = 60;

geometry_msgs::Point point(const Vec2& p, double z = 0.05) {
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = z;
  return out;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker base_marker(const std::string& ns, int id, int type,
                                       const std::string& frame_id, const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = 0.03;
  m.scale.y = 0.03;
  m.scale.z = 0.03;
  return m;
}

}  // namespace

nav_msgs::OccupancyGrid occupancy_grid(const ExploredGrid& grid, const std::string& frame_id,
                                       const ros::Time& stamp) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(grid.cell_m());
  msg.info.origin.orientation.w = 1.0;
  if (grid.empty()) return msg;
  const GridIndex lo = grid.touched_min(), hi = grid.touched_max();
  if (lo.ix > hi.ix || lo.iy > hi.iy) return msg;
  const int w = hi.ix - lo.ix + 1, h = hi.iy - lo.iy + 1;
  msg.info.width = static_cast<std::uint32_t>(w);
  msg.info.height = static_cast<std::uint32_t>(h);
  msg.info.origin.position.x = grid.origin_map().x() + lo.ix * grid.cell_m();
  msg.info.origin.position.y = grid.origin_map().y() + lo.iy * grid.cell_m();
  msg.data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const CellState s = grid.at(GridIndex{lo.ix + x, lo.iy + y});
      msg.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(x)] =
          s == CellState::kFree ? 0 : (s == CellState::kOccupied ? 100 : -1);
    }
  }
  return msg;
}

std::string describe(const PathFunction& phi) {
  char text[192];
  if (const auto* line = std::get_if<LinePath>(&phi)) {
    std::snprintf(text, sizeof text, "line %.6g %.6g %.6g", line->point_map.x(),
                  line->point_map.y(), line->heading_rad);
  } else if (const auto* circle = std::get_if<CirclePath>(&phi)) {
    std::snprintf(text, sizeof text, "circle %.6g %.6g %.6g", circle->centre_map.x(),
                  circle->centre_map.y(), circle->radius_m);
  } else {
    const auto& c = std::get<CubicPath>(phi);
    std::snprintf(text, sizeof text, "cubic %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g",
                  c.origin_map.x_m, c.origin_map.y_m, c.origin_map.yaw_rad, c.a, c.b, c.c, c.d,
                  c.x_end_m);
  }
  return text;
}

visualization_msgs::MarkerArray plan_markers(const Explorer& explorer, const std::string& frame_id,
                                             const ros::Time& stamp) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray array;
  Marker clear;
  clear.action = Marker::DELETEALL;
  array.markers.push_back(clear);

  const ExplorerOutput& out = explorer.output();
  Marker phi = base_marker("phi", 0, Marker::LINE_STRIP, frame_id, stamp);
  phi.scale.x = 0.06;
  phi.color = colour(0.1f, 0.4f, 1.0f);
  for (const Vec2& p : sample_path(out.phi, kPathDrawLengthM, kPathDrawPoints)) {
    phi.points.push_back(point(p, 0.08));
  }
  array.markers.push_back(phi);

  const PlanResult& plan = explorer.last_plan();
  int id = 0;
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    const Candidate& c = plan.candidates[i];
    Marker m = base_marker("candidates", id++, Marker::LINE_STRIP, frame_id, stamp);
    const bool chosen = !plan.stuck && i == plan.chosen_index;
    m.scale.x = chosen ? 0.05 : 0.015;
    m.color = c.feasible() ? colour(0.1f, 0.8f, 0.2f, chosen ? 1.0f : 0.6f)
                           : colour(0.9f, 0.1f, 0.1f, 0.4f);
    for (const Vec2& p : sample_path(PathFunction(c.path), kPathDrawLengthM, 12)) {
      m.points.push_back(point(p));
    }
    array.markers.push_back(m);
  }

  Marker vertices = base_marker("obstacle_vertices", 0, Marker::POINTS, frame_id, stamp);
  vertices.scale.x = 0.08;
  vertices.scale.y = 0.08;
  vertices.color = colour(1.0f, 0.6f, 0.0f);
  const Pose2& at = explorer.last_scan_pose();
  for (const Obstacle& o : explorer.last_scan().obstacles) {
    for (const Vec2& v : {o.right_vertex_base, o.left_vertex_base, o.nearest_vertex_base}) {
      vertices.points.push_back(point(at.to_parent(v), 0.1));
    }
  }
  array.markers.push_back(vertices);
  return array;
}

nav_msgs::Path coverage_stack_path(const std::vector<CoverageEntry>& stack,
                                   const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  path.header.stamp = stamp;
  path.poses.reserve(stack.size());
  for (const CoverageEntry& e : stack) {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = frame_id;
    p.header.stamp = ros::Time(std::max(0.0, e.time_s));
    const geometry_msgs::Transform t = transform_from_pose(e.pose_map);
    p.pose.position.x = t.translation.x;
    p.pose.position.y = t.translation.y;
    p.pose.orientation = t.rotation;
    path.poses.push_back(p);
  }
  return path;
}

}  // namespace rb5::ros1

#include "sim/world_loader.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include "common/polygon.hpp"
#include "io/file_bytes.hpp"
#include "sim/collision_map.hpp"
#include "sim/map_outside.hpp"
#include "sim/reachable_space.hpp"

namespace rb5::sim {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw WorldError(file + ": " + what);
}

// Shapes of the rb5 world format, before rasterisation.
struct PolygonShape {
  std::vector<Vec2> points;
};
struct CapsuleShape {  // a thick polyline (or a disc when it has one point)
  std::vector<Vec2> points;
  double radius_m = 0.1;
};
using Shape = std::variant<PolygonShape, CapsuleShape>;

struct Solid {
  Shape shape;
  double height_m = 0.0;
};

// Reads one YAML node with the path of keys that led to it, for error messages.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail_at(const std::string& where, const std::string& what) const {
    fail(file_, where + ": " + what);
  }
  void check_keys(const YAML::Node& node, const std::string& where,
                  const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail_at(where, "expected a mapping");
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail_at(where, "unknown key '" + key + "' (allowed: " + list + ")");
      }
    }
  }
  double number(const YAML::Node& node, const std::string& where) const {
    if (!node || !node.IsScalar()) fail_at(where, "expected a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail_at(where, "not a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail_at(where, "'" + node.as<std::string>() + "' is not a number");
    }
  }
  double positive(const YAML::Node& node, const std::string& where) const {
    const double v = number(node, where);
    if (!(v > 0.0)) fail_at(where, "must be positive");
    return v;
  }
  Vec2 point(const YAML::Node& node, const std::string& where) const {
    if (!node.IsSequence() || node.size() != 2) fail_at(where, "expected a point [x, y]");
    return {number(node[0], where), number(node[1], where)};
  }
  std::vector<Vec2> points(const YAML::Node& node, const std::string& where,
                           std::size_t min_count) const {
    if (!node.IsSequence()) fail_at(where, "expected a list of points [[x, y], ...]");
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < node.size(); ++i) {
      out.push_back(point(node[i], where + "[" + std::to_string(i) + "]"));
    }
    if (out.size() < min_count) {
      fail_at(where, "needs at least " + std::to_string(min_count) + " points");
    }
    return out;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

std::vector<Vec2> box_polygon(const Vec2& centre, const Vec2& size, double yaw_rad) {
  const Pose2 pose{centre.x(), centre.y(), yaw_rad};
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  return {pose.to_parent({-hx, -hy}), pose.to_parent({hx, -hy}), pose.to_parent({hx, hy}),
          pose.to_parent({-hx, hy})};
}

// One entry of `walls` or `obstacles`: exactly one shape key.
Solid read_solid(const Reader& r, const YAML::Node& node, const std::string& where,
                 double default_height_m, bool is_obstacle, std::string* name) {
  std::set<std::string> allowed = {"polyline", "thickness_m", "closed",  "box",
                                   "polygon",  "circle",      "height_m"};
  if (is_obstacle) allowed.insert("name");
  r.check_keys(node, where, allowed);
  int shapes = 0;
  for (const char* k : {"polyline", "box", "polygon", "circle"}) shapes += node[k] ? 1 : 0;
  if (shapes != 1) r.fail_at(where, "needs exactly one of polyline, box, polygon, circle");
  Solid solid;
  if (node["height_m"]) {
    solid.height_m = r.positive(node["height_m"], where + ".height_m");
  } else if (is_obstacle) {
    r.fail_at(where, "an obstacle needs height_m");
  } else {
    solid.height_m = default_height_m;
  }
  if (name != nullptr) *name = node["name"] ? node["name"].as<std::string>() : "";
  if ((node["thickness_m"] || node["closed"]) && !node["polyline"]) {
    r.fail_at(where, "thickness_m and closed belong to a polyline");
  }
  if (node["polyline"]) {
    CapsuleShape cap;
    cap.points = r.points(node["polyline"], where + ".polyline", 2);
    const double thickness =
        node["thickness_m"] ? r.positive(node["thickness_m"], where + ".thickness_m") : 0.2;
    cap.radius_m = 0.5 * thickness;
    if (node["closed"] && node["closed"].as<bool>(false)) cap.points.push_back(cap.points.front());
    solid.shape = cap;
  } else if (node["polygon"]) {
    solid.shape = PolygonShape{r.points(node["polygon"], where + ".polygon", 3)};
  } else if (node["box"]) {
    const YAML::Node b = node["box"];
    r.check_keys(b, where + ".box", {"centre", "size", "yaw_deg"});
    if (!b["centre"] || !b["size"]) r.fail_at(where + ".box", "needs centre and size");
    const Vec2 centre = r.point(b["centre"], where + ".box.centre");
    const Vec2 size = r.point(b["size"], where + ".box.size");
    if (!(size.x() > 0.0 && size.y() > 0.0)) r.fail_at(where + ".box.size", "must be positive");
    const double yaw =
        b["yaw_deg"] ? deg_to_rad(r.number(b["yaw_deg"], where + ".box.yaw_deg")) : 0.0;
    solid.shape = PolygonShape{box_polygon(centre, size, yaw)};
  } else {
    const YAML::Node c = node["circle"];
    r.check_keys(c, where + ".circle", {"centre", "radius_m"});
    if (!c["centre"] || !c["radius_m"]) r.fail_at(where + ".circle", "needs centre and radius_m");
    CapsuleShape cap;
    cap.points = {r.point(c["centre"], where + ".circle.centre")};
    cap.radius_m = r.positive(c["radius_m"], where + ".circle.radius_m");
    solid.shape = cap;
  }
  return solid;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

void bounds_of(const Shape& shape, Vec2& lo, Vec2& hi) {
  std::visit(
      [&](const auto& s) {
        double pad = 0.0;
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, CapsuleShape>) pad = s.radius_m;
        for (const Vec2& p : s.points) {
          lo = lo.cwiseMin(p - Vec2(pad, pad));
          hi = hi.cwiseMax(p + Vec2(pad, pad));
        }
      },
      shape);
}

// Raises the cells of row `iy` whose centre x is in [x0, x1] (clipped to the grid) that
// `inside` accepts to at least `height_m`. Returns the cells tested.
template <typename Inside>
std::size_t raise_row(HeightGrid& grid, int iy, double x0, double x1, float height_m,
                      const Inside& inside) {
  if (!(x0 <= x1)) return 0;
  // One cell of slack each side: the exact test below decides.
  const int ix0 = std::max(0, grid.cell_of({x0, 0.0}).ix - 1);
  const int ix1 = std::min(grid.width - 1, grid.cell_of({x1, 0.0}).ix + 1);
  std::size_t visited = 0;
  for (int ix = ix0; ix <= ix1; ++ix, ++visited) {
    if (!inside(grid.centre_of(ix, iy))) continue;
    float& h = grid.height_m[grid.index(ix, iy)];
    h = std::max(h, height_m);
  }
  return visited;
}

// The rows of the grid whose centres lie in [y0, y1].
std::pair<int, int> rows_of(const HeightGrid& grid, double y0, double y1) {
  return {std::max(0, grid.cell_of({0.0, y0}).iy),
          std::min(grid.height - 1, grid.cell_of({0.0, y1}).iy)};
}

// A polygon by scanlines: per row, the crossings of the row's centre line with the edges (the
// same arithmetic as point_in_polygon, so the same cells), filled between pairs. Work grows with
// rows x edges plus the cells filled, not with the bounding box x edges.
std::size_t rasterise_polygon(HeightGrid& grid, const std::vector<Vec2>& poly, float height_m,
                              std::vector<double>& crossings) {
  Vec2 lo = poly.front(), hi = poly.front();
  for (const Vec2& p : poly) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const auto [iy0, iy1] = rows_of(grid, lo.y(), hi.y());
  std::size_t visited = 0;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y = grid.centre_of(0, iy).y();
    crossings.clear();
    visited += poly.size();  // an edge test each
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[j];
      if ((a.y() > y) != (b.y() > y)) {
        crossings.push_back((b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x());
      }
    }
    std::sort(crossings.begin(), crossings.end());
    // Inside (even-odd) where an odd number of crossings lie strictly right of the centre.
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const double x0 = crossings[k], x1 = crossings[k + 1];
      visited += raise_row(grid, iy, x0, x1, height_m,
                           [&](const Vec2& c) { return c.x() >= x0 && c.x() < x1; });
    }
  }
  return visited;
}

// A disc or a thick segment a-b (radius r) by rows: per row, the interval of x where the row's
// centre line meets the capsule (the discs at both ends and the rectangle between them), then
// the exact distance test per cell.
std::size_t rasterise_capsule_segment(HeightGrid& grid, const Vec2& a, const Vec2& b, double r,
                                      float height_m) {
  const Vec2 d = b - a;
  const double len = d.norm();
  const Vec2 n = len > 0.0 ? Vec2(-d.y() / len, d.x() / len) : Vec2(0.0, 0.0);
  const Vec2 corners[4] = {a + r * n, b + r * n, b - r * n, a - r * n};
  const auto [iy0, iy1] = rows_of(grid, std::min(a.y(), b.y()) - r, std::max(a.y(), b.y()) + r);
  std::size_t visited = 0;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y = grid.centre_of(0, iy).y();
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
    visited += 6;  // two discs and four rectangle edges
    for (const Vec2& c : {a, b}) {
      const double dy = y - c.y();
      if (std::abs(dy) <= r) {
        const double half = std::sqrt(r * r - dy * dy);
        x0 = std::min(x0, c.x() - half);
        x1 = std::max(x1, c.x() + half);
      }
    }
    if (len > 0.0) {
      for (int k = 0; k < 4; ++k) {
        const Vec2& p = corners[k];
        const Vec2& q = corners[(k + 1) % 4];
        if ((p.y() - y) * (q.y() - y) > 0.0 || p.y() == q.y()) continue;
        const double x = p.x() + (q.x() - p.x()) * (y - p.y()) / (q.y() - p.y());
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
      }
    }
    visited += raise_row(grid, iy, x0, x1, height_m,
                         [&](const Vec2& c) { return distance_to_segment(c, a, b) <= r; });
  }
  return visited;
}

// Each shape only over its own rows and, per row, its own extent (a polyline segment by
// segment): a many-vertex polygon or many long diagonal walls cost their own area, not their
// bounding box times their vertex count. Returns the geometric tests made (cells tested, edges
// crossed with a row): the work.
std::size_t rasterise(HeightGrid& grid, const Solid& solid, std::vector<double>& crossings) {
  const auto h = static_cast<float>(solid.height_m);
  if (const auto* poly = std::get_if<PolygonShape>(&solid.shape)) {
    return rasterise_polygon(grid, poly->points, h, crossings);
  }
  const auto& cap = std::get<CapsuleShape>(solid.shape);
  if (cap.points.size() == 1) {
    return rasterise_capsule_segment(grid, cap.points[0], cap.points[0], cap.radius_m, h);
  }
  std::size_t visited = 0;
  for (std::size_t k = 0; k + 1 < cap.points.size(); ++k) {
    visited += rasterise_capsule_segment(grid, cap.points[k], cap.points[k + 1], cap.radius_m, h);
  }
  return visited;
}

std::vector<Vec2> outline_of(const Shape& shape) {
  if (const auto* poly = std::get_if<PolygonShape>(&shape)) return poly->points;
  const auto& cap = std::get<CapsuleShape>(shape);
  std::vector<Vec2> out;
  if (cap.points.size() == 1) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 16.0;
      out.push_back(cap.points[0] + cap.radius_m * Vec2(std::cos(a), std::sin(a)));
    }
  } else {
    out = cap.points;
  }
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

void check_start(const World& world, const RobotConfig& robot, const std::string& file) {
  const HeightGrid& g = world.grid;
  const GridIndex c = g.cell_of(world.start_map.position());
  const std::string where =
      "start pose (" + fmt(world.start_map.x_m) + ", " + fmt(world.start_map.y_m) + ")";
  if (!g.contains(c.ix, c.iy)) fail(file, where + " is outside the world");
  const CollisionMap collision(g, robot);
  if (collision.blocked(c.ix, c.iy)) fail(file, where + " is inside a wall or obstacle");
  if (collision.collides(world.start_map)) {
    fail(file, where + ": the robot's footprint overlaps a wall or obstacle");
  }
}

World load_rb5_world(const YAML::Node& doc, const std::string& file,
                     const WorldLoadOptions& options) {
  const Reader r(file);
  r.check_keys(doc, "world",
               {"rb5_world", "name", "description", "resolution_m", "wall_height_m", "start",
                "boundary", "goal", "walls", "obstacles"});
  if (!doc["rb5_world"] || doc["rb5_world"].as<std::string>("") != "1") {
    r.fail_at("rb5_world", "must be 1 (the format version)");
  }
  World world;
  world.source_path = file;
  world.name =
      doc["name"] ? doc["name"].as<std::string>() : std::filesystem::path(file).stem().string();
  const double res = doc["resolution_m"] ? r.number(doc["resolution_m"], "resolution_m") : 0.05;
  if (!(res >= 0.01 && res <= 0.5)) {
    r.fail_at("resolution_m", "bad resolution " + fmt(res) + " (must be in [0.01, 0.5] m)");
  }
  const double wall_h =
      doc["wall_height_m"] ? r.positive(doc["wall_height_m"], "wall_height_m") : 2.5;
  if (!doc["start"]) r.fail_at("start", "missing (start: {x_m, y_m, yaw_deg})");
  r.check_keys(doc["start"], "start", {"x_m", "y_m", "yaw_deg"});
  world.start_map = {
      r.number(doc["start"]["x_m"], "start.x_m"), r.number(doc["start"]["y_m"], "start.y_m"),
      doc["start"]["yaw_deg"]
          ? wrap_angle(deg_to_rad(r.number(doc["start"]["yaw_deg"], "start.yaw_deg")))
          : 0.0};
  if (doc["boundary"]) world.boundary_map = r.points(doc["boundary"], "boundary", 3);
  if (doc["goal"]) {
    r.check_keys(doc["goal"], "goal", {"x_m", "y_m", "radius_m"});
    world.goal = GoalRegion{
        {r.number(doc["goal"]["x_m"], "goal.x_m"), r.number(doc["goal"]["y_m"], "goal.y_m")},
        r.positive(doc["goal"]["radius_m"], "goal.radius_m")};
  }
  std::vector<Solid> solids;
  if (!doc["walls"] || !doc["walls"].IsSequence() || doc["walls"].size() == 0) {
    r.fail_at("walls", "missing or empty (a list of polyline/box/polygon/circle)");
  }
  for (std::size_t i = 0; i < doc["walls"].size(); ++i) {
    solids.push_back(
        read_solid(r, doc["walls"][i], "walls[" + std::to_string(i) + "]", wall_h, false, nullptr));
  }
  if (doc["obstacles"]) {
    if (!doc["obstacles"].IsSequence()) r.fail_at("obstacles", "expected a list");
    for (std::size_t i = 0; i < doc["obstacles"].size(); ++i) {
      const std::string where = "obstacles[" + std::to_string(i) + "]";
      std::string name;
      solids.push_back(read_solid(r, doc["obstacles"][i], where, wall_h, true, &name));
      world.obstacles.push_back(
          {name.empty() ? where : name, outline_of(solids.back().shape), solids.back().height_m});
    }
  }
  // Grid bounds: all geometry, the boundary and the start, plus a margin.
  Vec2 lo = world.start_map.position(), hi = lo;
  for (const Solid& s : solids) bounds_of(s.shape, lo, hi);
  for (const Vec2& p : world.boundary_map) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo -= Vec2(1.0, 1.0);
  hi += Vec2(1.0, 1.0);
  const double cells = (hi.x() - lo.x()) / res * (hi.y() - lo.y()) / res;
  // The simulator keeps ~40 bytes per cell (heights, collision and reachability maps, coverage):
  // 2e7 cells (e.g. 220 m x 220 m at 5 cm) is under 1 GB; 1e8 allowed ~4 GB.
  constexpr double kMaxCells = 2e7;
  if (cells > kMaxCells) {
    r.fail_at("resolution_m", "the world would need " + fmt(cells) + " cells (at most " +
                                  fmt(kMaxCells) + ": coarser resolution_m or smaller extent)");
  }
  world.grid.resolution_m = res;
  world.grid.origin_map = lo;
  world.grid.resize(static_cast<int>(std::ceil((hi.x() - lo.x()) / res)),
                    static_cast<int>(std::ceil((hi.y() - lo.y()) / res)));
  world.grid.outside_height_m = static_cast<float>(wall_h);
  std::vector<double> crossings;
  world.rasterise_tests = 0;
  for (const Solid& s : solids) world.rasterise_tests += rasterise(world.grid, s, crossings);
  check_start(world, options.robot, file);
  return world;
}

}  // namespace

void check_start_pose(const World& world, const RobotConfig& robot) {
  check_start(world, robot, world.source_path);
}

World world_from_occupancy(const OccupancyGrid& occupancy, const WorldLoadOptions& options,
                           const std::string& name, const std::string& source_path) {
  World world;
  world.name = name;
  world.source_path = source_path;
  world.grid.resolution_m = occupancy.resolution_m;
  world.grid.origin_map = occupancy.origin_map;
  world.grid.resize(occupancy.width, occupancy.height);
  const auto wall_h = static_cast<float>(options.map_wall_height_m);
  world.grid.outside_height_m = wall_h;
  for (std::size_t i = 0; i < occupancy.data.size(); ++i) {
    const int v = occupancy.data[i];
    if (v < 0) {
      world.grid.unknown[i] = 1;
      if (options.map_unknown_is_wall) world.grid.height_m[i] = wall_h;
    } else if (v > 50) {
      world.grid.height_m[i] = wall_h;
    }
  }
  return world;
}

namespace {

// How far [m] the footprint can drive straight on from `pose_map`, in steps of half a cell, up
// to `limit_m`.
double free_run_ahead_m(const CollisionMap& collision, const Pose2& pose_map, double limit_m) {
  const double step = 0.5 * collision.grid().resolution_m;
  const Vec2 ahead{std::cos(pose_map.yaw_rad), std::sin(pose_map.yaw_rad)};
  double run = 0.0;
  while (run + step <= limit_m) {
    const Vec2 p = pose_map.position() + (run + step) * ahead;
    if (collision.collides(Pose2{p.x(), p.y(), pose_map.yaw_rad})) break;
    run += step;
  }
  return run;
}

// Of 16 headings at `centre_map`, the collision-free one the footprint can drive farthest along
// (counted up to kStartViewM; ties: the first from east, anticlockwise). A person sets the robot
// down facing into the room, not a wall a metre away: facing one, a robot that must not turn
// into ground it has not seen (the safety filter's unknown-sweep rule) can neither turn nor
// drive (willow_garage_2010's first start faced its corridor's side wall: the frontier
// explorer stood still until it gave up, rb5 asked for help after 3 s).
std::optional<Pose2> most_open_heading(const CollisionMap& collision, const Vec2& centre_map) {
  constexpr int kHeadings = 16;
  std::optional<Pose2> best;
  double best_run = -1.0;
  for (int k = 0; k < kHeadings; ++k) {
    const Pose2 pose{centre_map.x(), centre_map.y(),
                     wrap_angle(k * 2.0 * std::numbers::pi / kHeadings)};
    if (collision.collides(pose)) continue;
    const double run = free_run_ahead_m(collision, pose, kStartViewM);
    if (run > best_run + 1e-9) {
      best_run = run;
      best = pose;
    }
  }
  return best;
}

}  // namespace

Pose2 automatic_start(const World& world, const RobotConfig& robot) {
  const CollisionMap collision(world.grid, robot);
  int count = 0;
  const std::vector<int> label = label_centre_components(collision, count);
  const HeightGrid& g = world.grid;
  // Regions by size, largest first. In each, the roomy cells (the robot can turn there) nearest
  // the region's centroid: maps often mark the outside of the building free too, and the
  // centroid of a building's region lies inside it.
  std::vector<std::size_t> size(static_cast<std::size_t>(count) + 1, 0);
  std::vector<Vec2> sum(static_cast<std::size_t>(count) + 1, Vec2::Zero());
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const auto l = static_cast<std::size_t>(label[g.index(ix, iy)]);
      if (l == 0) continue;
      ++size[l];
      sum[l] += g.centre_of(ix, iy);
    }
  }
  std::vector<int> order;
  for (int l = 1; l <= count; ++l) order.push_back(l);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return size[static_cast<std::size_t>(a)] > size[static_cast<std::size_t>(b)];
  });
  const double roomy = 0.5 * std::hypot(robot.length_m, robot.width_m) + 0.1;
  for (int l : order) {
    const Vec2 centroid =
        sum[static_cast<std::size_t>(l)] / static_cast<double>(size[static_cast<std::size_t>(l)]);
    double best_d = std::numeric_limits<double>::max();
    Vec2 best = Vec2::Zero();
    for (int iy = 0; iy < g.height; ++iy) {
      for (int ix = 0; ix < g.width; ++ix) {
        if (label[g.index(ix, iy)] != l || collision.clearance_m(ix, iy) < roomy) continue;
        const double d = (g.centre_of(ix, iy) - centroid).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = g.centre_of(ix, iy);
        }
      }
    }
    if (best_d == std::numeric_limits<double>::max()) continue;
    if (const std::optional<Pose2> pose = most_open_heading(collision, best)) return *pose;
  }
  throw WorldError(
      world.source_path +
      ": no start pose found: the robot's footprint has room to turn nowhere in the map");
}

World load_world(const std::string& yaml_path, const WorldLoadOptions& options) {
  if (!(std::isfinite(options.map_wall_height_m) && options.map_wall_height_m > 0.0)) {
    fail(yaml_path,
         "map wall height " + fmt(options.map_wall_height_m) + " m must be a finite number > 0");
  }
  std::string text;
  try {
    text = io::read_file_text(yaml_path);  // regular files only: a FIFO would hang the reader
  } catch (const std::runtime_error& e) {
    fail(yaml_path, std::string("cannot read the world file: ") + e.what());
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(yaml_path, std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap()) fail(yaml_path, "expected a mapping (an rb5 world or a map_server YAML)");
  if (doc["image"]) {
    const MapServerMetadata meta = read_map_server_yaml(yaml_path);
    MapImage image;
    try {
      // A FIFO or device as the image would hang the reader (a missing one it reports itself).
      std::error_code ec;
      if (std::filesystem::exists(meta.image_path, ec)) {
        ::close(io::open_regular_file(meta.image_path));
      }
      image = read_map_image(meta.image_path);
    } catch (const std::exception& e) {  // WorldError, or not a regular file
      fail(yaml_path, std::string("image: ") + e.what());
    }
    OccupancyGrid occupancy = axis_aligned(occupancy_from_image(image, meta));
    mask_outside_polygon(occupancy, options.map_boundary_map);
    if (options.map_outside_from_border) {
      mask_outside_from_border(occupancy, options.map_outside_gap_m);
    }
    World world = world_from_occupancy(
        occupancy, options, std::filesystem::path(yaml_path).parent_path().filename().string(),
        yaml_path);
    if (world.name.empty() || world.name == ".") {
      world.name = std::filesystem::path(yaml_path).stem().string();
    }
    world.warnings = meta.warnings;
    if (options.map_boundary_map.size() >= 3) world.boundary_map = options.map_boundary_map;
    world.start_map = automatic_start(world, options.robot);
    return world;
  }
  if (!doc["rb5_world"]) {
    fail(yaml_path,
         "neither an rb5 world (no 'rb5_world: 1' key) nor a map_server map (no 'image' key)");
  }
  return load_rb5_world(doc, yaml_path, options);
}

}  // namespace rb5::sim

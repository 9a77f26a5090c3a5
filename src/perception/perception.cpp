#include "perception/perception.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rb5 {
namespace {

constexpr std::uint16_t kNoBin = std::numeric_limits<std::uint16_t>::max();
constexpr float kInf = std::numeric_limits<float>::infinity();

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("Perception: " + message);
}

void require_finite(double value, const char* name) {
  if (!std::isfinite(value)) fail(std::string(name) + " is not finite");
}

// atan2 for x > 0 with |error| < 2e-5 rad: bins are >= 1.7e-4 rad wide, and std::atan2 per
// point would dominate the cloud path.
inline float fast_atan2_pos_x(float y, float x) {
  const bool swap = std::fabs(y) > x;
  const float r = swap ? x / y : y / x;
  const float r2 = r * r;
  float a =
      r *
      (0.99997726F +
       r2 * (-0.33262347F +
             r2 * (0.19354346F + r2 * (-0.11643287F + r2 * (0.05265332F + r2 * -0.01172120F)))));
  if (swap) a = (y > 0.0F ? std::numbers::pi_v<float> / 2 : -std::numbers::pi_v<float> / 2) - a;
  return a;
}

}  // namespace

Perception::Perception(const PerceptionConfig& config, const CameraConfig& camera,
                       const RobotConfig& robot)
    : config_(config), camera_(camera), robot_(robot) {
  config_.validate();
  check_intrinsics(camera_.intrinsics, "camera.intrinsics");
  const CameraExtrinsics& e = camera_.extrinsics;
  require_finite(e.x_m, "camera.extrinsics.x_m");
  require_finite(e.y_m, "camera.extrinsics.y_m");
  require_finite(e.z_m, "camera.extrinsics.z_m");
  require_finite(e.pitch_down_rad, "camera.extrinsics.pitch_down_rad");
  require_finite(e.yaw_rad, "camera.extrinsics.yaw_rad");
  if (e.z_m <= 0.0) fail("camera.extrinsics.z_m must be > 0 (the camera is above the ground)");
  if (std::fabs(e.pitch_down_rad) >= deg_to_rad(80.0)) {
    fail("camera.extrinsics.pitch_down_rad must be within +-80 deg");
  }
  if (!(robot_.clearance_m >= 0.0) || !std::isfinite(robot_.clearance_m)) {
    fail("robot.clearance_m must be finite and >= 0");
  }
  if (!(robot_.width_m > 0.0) || !std::isfinite(robot_.width_m)) {
    fail("robot.width_m must be finite and > 0");
  }
  if (!(robot_.length_m > 0.0) || !std::isfinite(robot_.length_m)) {
    fail("robot.length_m must be finite and > 0");
  }
  band_min_m_ = robot_.clearance_m;
  band_max_m_ = robot_.height_m + config_.height_margin_m;
  if (!std::isfinite(band_max_m_) || !(band_max_m_ > band_min_m_)) {
    fail("robot.height_m + perception.height_margin_m must be above robot.clearance_m");
  }
  camera_height_m_ = e.z_m;

  // Optical (z fwd, x right, y down) -> body (x fwd, y left, z up) = (z_o, -x_o, -y_o), then
  // pitched nose-down by R_y(pitch): the result is the camera-ground frame (origin on the ground
  // under the optical centre, x = horizontal camera heading, z up). Yaw is applied per bin at
  // the end, so the per-pixel work stays in this frame.
  const double c = std::cos(e.pitch_down_rad), s = std::sin(e.pitch_down_rad);
  rot_[0] = 0.0, rot_[1] = -s, rot_[2] = c;      // x_g from (x_o, y_o, z_o)
  rot_[3] = -1.0, rot_[4] = 0.0, rot_[5] = 0.0;  // y_g
  rot_[6] = 0.0, rot_[7] = -c, rot_[8] = -s;     // z_g

  // Ray look-up tables (z_optical = 1) and the bearing extent of the image.
  const CameraIntrinsics& in = camera_.intrinsics;
  const auto w = static_cast<std::size_t>(in.width_px);
  const auto h = static_cast<std::size_t>(in.height_px);
  ray_col_.resize(3 * w);
  ray_row_.resize(3 * h);
  for (std::size_t u = 0; u < w; ++u) {
    const double xo = (static_cast<double>(u) - in.cx_px) / in.fx_px;
    for (int i = 0; i < 3; ++i) ray_col_[3 * u + i] = static_cast<float>(rot_[3 * i] * xo);
  }
  for (std::size_t v = 0; v < h; ++v) {
    const double yo = (static_cast<double>(v) - in.cy_px) / in.fy_px;
    for (int i = 0; i < 3; ++i) {
      ray_row_[3 * v + i] = static_cast<float>(rot_[3 * i + 1] * yo + rot_[3 * i + 2]);
    }
  }
  std::vector<double> bearing(w * h, std::numeric_limits<double>::quiet_NaN());
  double bmin = std::numeric_limits<double>::infinity(), bmax = -bmin;
  for (std::size_t v = 0; v < h; ++v) {
    for (std::size_t u = 0; u < w; ++u) {
      const double dx = double{ray_col_[3 * u]} + double{ray_row_[3 * v]};
      const double dy = double{ray_col_[3 * u + 1]} + double{ray_row_[3 * v + 1]};
      if (dx <= 1e-6) continue;  // a ray pointing backwards never reaches the ground ahead
      const double b = std::atan2(dy, dx);
      bearing[v * w + u] = b;
      bmin = std::min(bmin, b);
      bmax = std::max(bmax, b);
    }
  }
  if (!(bmax > bmin)) fail("camera.intrinsics give no field of view ahead");
  const double res = config_.bearing_resolution_rad;
  bin_count_ = static_cast<std::size_t>(std::ceil((bmax - bmin) / res));
  if (bin_count_ >= kNoBin) fail("too many bearing bins: raise perception.bearing_resolution_rad");
  bearing_rel_min_rad_ = 0.5 * (bmin + bmax) - 0.5 * static_cast<double>(bin_count_) * res;
  pixel_bin_.assign(w * h, kNoBin);
  for (std::size_t i = 0; i < w * h; ++i) {
    if (std::isnan(bearing[i])) continue;
    pixel_bin_[i] = static_cast<std::uint16_t>(bin_of_relative_bearing(bearing[i]));
  }

  bins_.resize(bin_count_);
  scan_.points.reserve(bin_count_);
  scan_.obstacles.reserve(bin_count_);
  scan_.negative_obstacles.reserve(bin_count_);
  scan_.free_space.range_m.assign(bin_count_, config_.range_limit_m);
  scan_.free_space.observed.assign(bin_count_, false);
  scan_.free_space.origin_base = Vec2(e.x_m, e.y_m);
  scan_.free_space.bearing_min_rad = e.yaw_rad + bearing_rel_min_rad_;
  scan_.free_space.bearing_step_rad = res;
  scan_.range_limit_m = config_.range_limit_m;
  scan_.fov_origin_base = scan_.free_space.origin_base;
  const double right = scan_.free_space.bearing_min_rad;
  const double left = right + static_cast<double>(bin_count_) * res;
  scan_.fov_right_base =
      scan_.fov_origin_base + config_.range_limit_m * Vec2(std::cos(right), std::sin(right));
  scan_.fov_left_base =
      scan_.fov_origin_base + config_.range_limit_m * Vec2(std::cos(left), std::sin(left));
  scan_.nearest_ahead_m = std::numeric_limits<double>::infinity();
}

void Perception::check_intrinsics(const CameraIntrinsics& in, const char* what) const {
  // Strings are built only on failure: this runs every frame and must not allocate.
  if (in.width_px <= 0 || in.height_px <= 0 || in.width_px > 16384 || in.height_px > 16384) {
    fail(std::string(what) + " size " + std::to_string(in.width_px) + " x " +
         std::to_string(in.height_px) + " px is not in [1, 16384]");
  }
  const double values[] = {in.fx_px, in.fy_px, in.cx_px, in.cy_px};
  const char* names[] = {".fx_px", ".fy_px", ".cx_px", ".cy_px"};
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(values[i])) fail(std::string(what) + names[i] + " is not finite");
  }
  if (!(in.fx_px > 0.0) || !(in.fy_px > 0.0))
    fail(std::string(what) + " focal lengths must be > 0");
}

std::size_t Perception::bin_of_relative_bearing(double bearing_rel_rad) const {
  const double k =
      std::floor((bearing_rel_rad - bearing_rel_min_rad_) / config_.bearing_resolution_rad);
  if (k < 0.0) return 0;
  return std::min(static_cast<std::size_t>(k), bin_count_ - 1);
}

void Perception::begin_frame(std::size_t input_points) {
  for (BinAccumulator& b : bins_) {
    b = BinAccumulator{kInf, 0.0F, 0.0F, 0U, 0U, kInf, 0.0F, 0.0F};
  }
  scan_.input_points = input_points;
  scan_.valid_points = 0;
}

inline void Perception::accumulate(std::size_t bin, float x_rel_m, float y_rel_m, float z_m) {
  BinAccumulator& b = bins_[bin];
  ++b.valid_returns;  // any return: the bin is looked at (step 3)
  const float range2 = x_rel_m * x_rel_m + y_rel_m * y_rel_m;
  const auto limit = static_cast<float>(config_.range_limit_m);
  if (z_m < -static_cast<float>(config_.negative_obstacle_depth_m)) {
    // Step 4: the ray went below the ground; it crossed z = 0 at this fraction of the way.
    const auto cam_z = static_cast<float>(camera_height_m_);
    const float f = cam_z / (cam_z - z_m);
    const float cross_range = f * std::sqrt(range2);
    if (cross_range <= limit) {
      ++b.drop_returns;
      if (cross_range < b.drop_range_m) {
        b.drop_range_m = cross_range;
        b.drop_x_rel_m = f * x_rel_m;
        b.drop_y_rel_m = f * y_rel_m;
      }
    }
  }
  if (range2 > limit * limit) return;  // step 5
  ++scan_.valid_points;
  if (z_m < static_cast<float>(band_min_m_) || z_m > static_cast<float>(band_max_m_)) return;
  if (range2 < b.nearest_range2_m2) {  // step 6
    b.nearest_range2_m2 = range2;
    b.nearest_x_rel_m = x_rel_m;
    b.nearest_y_rel_m = y_rel_m;
  }
}

const Scan& Perception::update(const DepthImageView& depth) {
  const CameraIntrinsics& in = camera_.intrinsics;
  if (depth.width_px == 0 && depth.height_px == 0) {  // no pixels at all: blind, not an error
    begin_frame(0);
    finish_frame();
    return scan_;
  }
  if (depth.width_px != depth.intrinsics.width_px ||
      depth.height_px != depth.intrinsics.height_px) {
    fail("depth image is " + std::to_string(depth.width_px) + " x " +
         std::to_string(depth.height_px) + " px but its intrinsics say " +
         std::to_string(depth.intrinsics.width_px) + " x " +
         std::to_string(depth.intrinsics.height_px));
  }
  check_intrinsics(depth.intrinsics, "depth image intrinsics");
  const auto same = [](double a, double b) {
    return std::fabs(a - b) <= 1e-6 * (1.0 + std::fabs(b));
  };
  if (depth.width_px != in.width_px || depth.height_px != in.height_px ||
      !same(depth.intrinsics.fx_px, in.fx_px) || !same(depth.intrinsics.fy_px, in.fy_px) ||
      !same(depth.intrinsics.cx_px, in.cx_px) || !same(depth.intrinsics.cy_px, in.cy_px)) {
    std::ostringstream os;
    os << "depth image intrinsics (" << depth.width_px << " x " << depth.height_px << " px, fx "
       << depth.intrinsics.fx_px << ", fy " << depth.intrinsics.fy_px << ", cx "
       << depth.intrinsics.cx_px << ", cy " << depth.intrinsics.cy_px
       << ") differ from the configured camera's (" << in.width_px << " x " << in.height_px
       << " px, fx " << in.fx_px << ", fy " << in.fy_px << ", cx " << in.cx_px << ", cy "
       << in.cy_px << ")";
    fail(os.str());
  }
  if (depth.data == nullptr) fail("depth image data is null");
  const std::size_t w = static_cast<std::size_t>(depth.width_px);
  const std::size_t stride = depth.row_stride_px == 0 ? w : depth.row_stride_px;
  if (stride < w) {
    fail("depth image row stride " + std::to_string(stride) + " px is less than its width " +
         std::to_string(w) + " px");
  }
  if (!std::isfinite(depth.depth_scale_m) || !(depth.depth_scale_m > 0.0) ||
      depth.depth_scale_m > 1.0) {
    fail("depth image depth_scale_m " + std::to_string(depth.depth_scale_m) +
         " must be in (0, 1] m per unit");
  }

  const std::size_t h = static_cast<std::size_t>(depth.height_px);
  begin_frame(w * h);
  const auto scale = static_cast<float>(depth.depth_scale_m);
  const auto cam_z = static_cast<float>(camera_height_m_);
  for (std::size_t v = 0; v < h; ++v) {
    const std::uint16_t* row = depth.data + v * stride;
    const std::uint16_t* row_bin = pixel_bin_.data() + v * w;
    const float rx = ray_row_[3 * v], ry = ray_row_[3 * v + 1], rz = ray_row_[3 * v + 2];
    for (std::size_t u = 0; u < w; ++u) {
      const std::uint16_t d = row[u];
      if (d == 0) continue;  // step 1: no return
      const std::uint16_t bin = row_bin[u];
      if (bin == kNoBin) continue;
      const float z_o = static_cast<float>(d) * scale;
      const float* col = &ray_col_[3 * u];
      accumulate(bin, z_o * (col[0] + rx), z_o * (col[1] + ry), cam_z + z_o * (col[2] + rz));
    }
  }
  finish_frame();
  return scan_;
}

const Scan& Perception::update(const PointCloudView& cloud) {
  if (cloud.point_count > 0 && cloud.data == nullptr) {
    fail("point cloud data is null but point_count is " + std::to_string(cloud.point_count));
  }
  if (cloud.stride_floats < 3) {
    fail("point cloud stride_floats " + std::to_string(cloud.stride_floats) +
         " is less than 3 (x, y, z)");
  }
  if (cloud.point_count > std::numeric_limits<std::size_t>::max() / cloud.stride_floats) {
    fail("point cloud point_count * stride_floats overflows");
  }
  begin_frame(cloud.point_count);
  const float r[9] = {
      static_cast<float>(rot_[0]), static_cast<float>(rot_[1]), static_cast<float>(rot_[2]),
      static_cast<float>(rot_[3]), static_cast<float>(rot_[4]), static_cast<float>(rot_[5]),
      static_cast<float>(rot_[6]), static_cast<float>(rot_[7]), static_cast<float>(rot_[8])};
  const auto cam_z = static_cast<float>(camera_height_m_);
  const auto bmin = static_cast<float>(bearing_rel_min_rad_);
  const auto inv_res = static_cast<float>(1.0 / config_.bearing_resolution_rad);
  const auto nbins = static_cast<float>(bin_count_);
  const float* p = cloud.data;
  for (std::size_t i = 0; i < cloud.point_count; ++i, p += cloud.stride_floats) {
    const float xo = p[0], yo = p[1], zo = p[2];
    // Step 1: NaN/inf fail the comparison; all-zero is librealsense's "no return".
    if (!(std::fabs(xo) <= 1e30F && std::fabs(yo) <= 1e30F && std::fabs(zo) <= 1e30F)) continue;
    if (xo == 0.0F && yo == 0.0F && zo == 0.0F) continue;
    const float x = r[0] * xo + r[1] * yo + r[2] * zo;
    const float y = r[3] * xo + r[4] * yo + r[5] * zo;
    const float z = cam_z + r[6] * xo + r[7] * yo + r[8] * zo;
    if (!(x > 1e-6F)) continue;  // behind the camera: outside the field of view
    const float k = (fast_atan2_pos_x(y, x) - bmin) * inv_res;
    if (!(k >= 0.0F && k < nbins)) continue;  // outside the field of view
    accumulate(static_cast<std::size_t>(k), x, y, z);
  }
  finish_frame();
  return scan_;
}

void Perception::finish_frame() {
  const CameraExtrinsics& e = camera_.extrinsics;
  const double cy = std::cos(e.yaw_rad), sy = std::sin(e.yaw_rad);
  const Vec2 origin(e.x_m, e.y_m);
  const auto to_base = [&](double xr, double yr) {
    return Vec2(origin.x() + cy * xr - sy * yr, origin.y() + sy * xr + cy * yr);
  };
  const double res = config_.bearing_resolution_rad;
  const double bearing_min = scan_.free_space.bearing_min_rad;
  const auto min_drop = static_cast<std::uint32_t>(config_.negative_obstacle_min_points);

  scan_.points.clear();
  scan_.obstacles.clear();
  scan_.negative_obstacles.clear();
  scan_.nearest_ahead_m = std::numeric_limits<double>::infinity();
  const double corridor_half = robot_.half_width_m() + config_.corridor_margin_m;
  const double front_x = 0.5 * robot_.length_m;
  bool in_negative = false;

  for (std::size_t k = 0; k < bin_count_; ++k) {
    const BinAccumulator& b = bins_[k];
    scan_.free_space.observed[k] = b.valid_returns > 0;
    const bool has_obstacle = b.nearest_range2_m2 < kInf;
    const bool has_drop = b.drop_returns >= min_drop;
    // Negative obstacles: runs of consecutive bins where the floor stops being seen.
    if (has_drop) {
      const double lo = bearing_min + static_cast<double>(k) * res;
      if (in_negative) {
        NegativeObstacle& n = scan_.negative_obstacles.back();
        n.bearing_max_rad = lo + res;
        n.range_m = std::min(n.range_m, double{b.drop_range_m});
      } else {
        scan_.negative_obstacles.push_back({lo, lo + res, double{b.drop_range_m}});
      }
    }
    in_negative = has_drop;

    const float obstacle_range = has_obstacle ? std::sqrt(b.nearest_range2_m2) : kInf;
    if (!has_obstacle && !has_drop) {
      scan_.free_space.range_m[k] = config_.range_limit_m;
      continue;
    }
    const bool use_drop = has_drop && b.drop_range_m < obstacle_range;
    const float xr = use_drop ? b.drop_x_rel_m : b.nearest_x_rel_m;
    const float yr = use_drop ? b.drop_y_rel_m : b.nearest_y_rel_m;
    ScanPoint p;
    p.point_base = to_base(double{xr}, double{yr});
    p.bearing_rad = e.yaw_rad + std::atan2(double{yr}, double{xr});
    p.range_m = use_drop ? double{b.drop_range_m} : double{obstacle_range};
    p.from_negative_obstacle = use_drop;
    scan_.free_space.range_m[k] = p.range_m;
    scan_.points.push_back(p);

    // Nearest obstacle ahead, from the robot front, inside the swept corridor.
    if (std::fabs(p.point_base.y()) <= corridor_half && p.point_base.x() > 0.0) {
      scan_.nearest_ahead_m =
          std::min(scan_.nearest_ahead_m, std::max(0.0, p.point_base.x() - front_x));
    }
  }

  // Clustering (paper Sec. III-A): consecutive points in bearing order closer than epsilon.
  const double eps = config_.cluster_epsilon_m;
  for (std::size_t i = 0; i < scan_.points.size(); ++i) {
    const ScanPoint& p = scan_.points[i];
    if (i == 0 || (p.point_base - scan_.points[i - 1].point_base).norm() >= eps) {
      Obstacle o;
      o.first_index = i;
      o.right_vertex_base = p.point_base;
      o.left_vertex_base = p.point_base;
      o.nearest_vertex_base = p.point_base;
      o.nearest_range_m = p.range_m;
      scan_.obstacles.push_back(o);
    }
    Obstacle& o = scan_.obstacles.back();
    o.last_index = i;
    o.left_vertex_base = p.point_base;
    if (p.range_m < o.nearest_range_m) {
      o.nearest_range_m = p.range_m;
      o.nearest_vertex_base = p.point_base;
    }
  }
}

}  // namespace rb5

#include "sim/depth_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "common/depth_image_limits.hpp"
#include "sim/depth_noise.hpp"

namespace rb5::sim {

namespace {

constexpr double kBinStepRad = 0.1 * std::numbers::pi / 180.0;

}  // namespace

DepthCamera::DepthCamera(const CameraConfig& camera, const DepthNoiseConfig& noise,
                         std::uint64_t seed)
    : camera_(camera), noise_(noise), noise_key_(mix64(seed * kNoiseGolden + 1ull)) {
  const CameraIntrinsics& in = camera_.intrinsics;
  // Before anything is allocated: the pixel tables below take 24 bytes per pixel.
  if (in.width_px <= 0 || in.height_px <= 0 || in.width_px > kMaxDepthImageSidePx ||
      in.height_px > kMaxDepthImageSidePx) {
    throw std::invalid_argument("DepthCamera: camera.intrinsics size " +
                                std::to_string(in.width_px) + " x " + std::to_string(in.height_px) +
                                " px is not in [1, " + std::to_string(kMaxDepthImageSidePx) + "]");
  }
  if (!(in.fx_px > 0.0) || !(in.fy_px > 0.0)) {
    throw std::invalid_argument("DepthCamera: camera.intrinsics fx_px/fy_px must be > 0");
  }
  if (!(noise_.depth_rms_per_m2 >= 0.0) || !(noise_.dropout_probability >= 0.0) ||
      noise_.dropout_probability > 1.0 || !(noise_.max_range_m > camera_.min_range_m)) {
    throw std::invalid_argument("DepthCamera: bad noise configuration");
  }
  // Each draw is (T[a] + T[b]) of two independent table entries, scaled to unit variance, so
  // sigma is exactly depth_rms_per_m2 * z^2 (see depth_noise.hpp).
  gaussian_table_ = make_gaussian_table();

  const std::size_t n =
      static_cast<std::size_t>(in.width_px) * static_cast<std::size_t>(in.height_px);
  std::vector<double> bearing(n);
  pixel_slope_.resize(n);
  pixel_depth_per_m_.resize(n);
  const double th = camera_.extrinsics.pitch_down_rad;
  const double ct = std::cos(th), st = std::sin(th);
  const double cy = std::cos(camera_.extrinsics.yaw_rad), sy = std::sin(camera_.extrinsics.yaw_rad);
  double bmin = std::numeric_limits<double>::max(), bmax = -bmin;
  max_slope_ = -std::numeric_limits<double>::max();
  for (int v = 0; v < in.height_px; ++v) {
    for (int u = 0; u < in.width_px; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.width_px) +
                            static_cast<std::size_t>(u);
      const double left = -(u - in.cx_px) / in.fx_px;
      const double up = -(v - in.cy_px) / in.fy_px;
      // Optical ray (x right, y down, z = 1) in the camera body frame pitched down by th.
      const double fx = ct + up * st;
      const double fz = -st + up * ct;
      const double dx = cy * fx - sy * left;
      const double dy = sy * fx + cy * left;
      const double h = std::hypot(dx, dy);
      pixel_slope_[i] = static_cast<float>(fz / h);
      pixel_depth_per_m_[i] = static_cast<float>(1.0 / h);
      bearing[i] = std::atan2(dy, dx);
      bmin = std::min(bmin, bearing[i]);
      bmax = std::max(bmax, bearing[i]);
      max_slope_ = std::max(max_slope_, static_cast<double>(pixel_slope_[i]));
    }
  }
  bin_step_rad_ = kBinStepRad;
  bin_min_rad_ = bmin - 0.5 * bin_step_rad_;
  bin_count_ = static_cast<std::size_t>(std::ceil((bmax - bin_min_rad_) / bin_step_rad_)) + 1;
  if (bin_count_ > 65535) throw std::invalid_argument("DepthCamera: field of view too wide");
  pixel_bin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pixel_bin_[i] = static_cast<std::uint16_t>(std::min<std::size_t>(
        bin_count_ - 1, static_cast<std::size_t>((bearing[i] - bin_min_rad_) / bin_step_rad_)));
  }
  runs_.resize(bin_count_ * kMaxRunsPerBin);
  bin_cast_.assign(bin_count_, DepthBinCast{0, 0, 0.0f});
  block_range_m_.assign(bin_count_, 0.0);
  depth_.assign(n, 0);
  row_z_m_.assign(static_cast<std::size_t>(in.width_px), 0.0f);
}

double DepthCamera::bin_bearing_base_rad(std::size_t bin) const {
  return camera_.extrinsics.yaw_rad + bin_min_rad_ +
         (static_cast<double>(bin) + 0.5) * bin_step_rad_;
}

void DepthCamera::cast_bins(const HeightGrid& grid) {
  const double res = grid.resolution_m;
  const double limit = noise_.max_range_m;
  const double zc = camera_height_m_;
  const double blocking = static_cast<double>(blocking_height_m_);
  std::size_t next = 0;  // the first free slot of runs_
  for (std::size_t b = 0; b < bin_count_; ++b) {
    DepthRun* runs = &runs_[next];
    std::size_t count = 0;
    block_range_m_[b] = limit;
    const double a =
        camera_yaw_map_rad_ + bin_min_rad_ + (static_cast<double>(b) + 0.5) * bin_step_rad_;
    const double dx = std::cos(a), dy = std::sin(a);
    // Amanatides & Woo traversal in cell units.
    const double gx = (camera_ground_map_.x() - grid.origin_map.x()) / res;
    const double gy = (camera_ground_map_.y() - grid.origin_map.y()) / res;
    int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
    const int step_x = dx >= 0.0 ? 1 : -1, step_y = dy >= 0.0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double t_dx = dx != 0.0 ? res / std::abs(dx) : inf;
    const double t_dy = dy != 0.0 ? res / std::abs(dy) : inf;
    double t_x = dx != 0.0 ? ((step_x > 0 ? (ix + 1 - gx) : (gx - ix)) * res) / std::abs(dx) : inf;
    double t_y = dy != 0.0 ? ((step_y > 0 ? (iy + 1 - gy) : (gy - iy)) * res) / std::abs(dy) : inf;
    double t = 0.0;
    float current = 0.0f;
    bool blocked_found = false;
    while (t < limit) {
      const float h = grid.at(ix, iy);
      if (h != current) {
        if (current > 0.0f && count > 0) runs[count - 1].r_out_m = static_cast<float>(t);
        if (h > 0.0f) {
          if (count == kMaxRunsPerBin) break;
          runs[count++] = {static_cast<float>(t), std::numeric_limits<float>::max(), h};
          if (!blocked_found && static_cast<double>(h) >= blocking) {
            block_range_m_[b] = t;
            blocked_found = true;
          }
          // Every pixel ray of this bin meets this run's face: nothing behind it is visible.
          if (static_cast<double>(h) >= zc + max_slope_ * t) break;
        }
        current = h;
      }
      if (t_x < t_y) {
        t = t_x;
        t_x += t_dx;
        ix += step_x;
      } else {
        t = t_y;
        t_y += t_dy;
        iy += step_y;
      }
    }
    bin_cast_[b] = {static_cast<std::uint32_t>(next), static_cast<std::uint32_t>(count),
                    static_cast<float>(std::min(t, limit))};
    next += count;
  }
}

DepthImageView DepthCamera::render(const HeightGrid& grid, const Pose2& pose_map) {
  const CameraExtrinsics& ex = camera_.extrinsics;
  camera_ground_map_ = pose_map.to_parent({ex.x_m, ex.y_m});
  camera_yaw_map_rad_ = pose_map.yaw_rad;  // bins are measured from base_link's heading
  camera_height_m_ = ex.z_m;
  cast_bins(grid);

  const float zc = static_cast<float>(camera_height_m_);
  const float min_range = static_cast<float>(camera_.min_range_m);
  const float max_range = static_cast<float>(noise_.max_range_m);
  const float sigma_k = static_cast<float>(noise_.depth_rms_per_m2);
  const auto drop_threshold =
      static_cast<std::uint32_t>(noise_.dropout_probability * 16777216.0);  // of 2^24
  const float inv_scale = static_cast<float>(1.0 / camera_.depth_scale_m);
  const bool noisy = noise_enabled_;
  NoiseRow noise;
  noise.gaussian_table = gaussian_table_.data();
  noise.sigma_per_m2 = sigma_k;
  noise.drop_threshold = drop_threshold;
  noise.min_range_m = min_range;
  noise.max_range_m = max_range;
  noise.inv_scale = inv_scale;
  const std::uint64_t frame_key = mix64(noise_key_ + frame_count_ * kNoiseGolden);
  ++frame_count_;
  const auto width = static_cast<std::size_t>(camera_.intrinsics.width_px);
  const std::size_t n = depth_.size();
  float* row_z = row_z_m_.data();
  // Row by row: first the true depth of each pixel (0: no return, sim/depth_geometry.hpp), then
  // noise, dropouts and quantisation in a second loop without the first one's data-dependent
  // branches (vectorised, see depth_noise.hpp).
  GeometryRow geometry;
  geometry.bins = bin_cast_.data();
  geometry.runs = runs_.data();
  geometry.camera_z_m = zc;
  geometry.max_range_m = max_range;
  for (std::size_t row = 0; row < n; row += width) {
    geometry.pixel_bin = &pixel_bin_[row];
    geometry.pixel_slope = &pixel_slope_[row];
    geometry.pixel_depth_per_m = &pixel_depth_per_m_[row];
    true_depth_row(geometry, row_z, width);
    std::uint16_t* out = &depth_[row];
    if (noisy) {
      noise.first_key = frame_key + row * kNoiseGolden;
      noisy_row(noise, row_z, out, width);
      continue;
    }
    for (std::size_t u = 0; u < width; ++u) {
      const float z = row_z[u];
      out[u] = z >= min_range && z <= max_range
                   ? static_cast<std::uint16_t>(std::min(65535.0f, z * inv_scale + 0.5f))
                   : std::uint16_t{0};
    }
  }
  DepthImageView view;
  view.data = depth_.data();
  view.width_px = camera_.intrinsics.width_px;
  view.height_px = camera_.intrinsics.height_px;
  view.row_stride_px = static_cast<std::size_t>(camera_.intrinsics.width_px);
  view.depth_scale_m = camera_.depth_scale_m;
  view.intrinsics = camera_.intrinsics;
  return view;
}

}  // namespace rb5::sim

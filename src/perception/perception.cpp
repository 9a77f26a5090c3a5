#include "perception/perception.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/depth_image_limits.hpp"

namespace rb5 {
namespace {

constexpr std::uint16_t kNoBin = std::numeric_limits<std::uint16_t>::max();
constexpr float kInf = std::numeric_limits<float>::infinity();
// The depth path's "no obstacle" key: finite, so that row bits packed into it keep it a number.
constexpr float kNoObstacleKey = 1e30F;
constexpr std::size_t kCloudChunk = 512;  // points per pass-1 chunk (scratch buffers in L1)

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("Perception: " + message);
}

void require_finite(double value, const char* name) {
  if (!std::isfinite(value)) fail(std::string(name) + " is not finite");
}

// atan2 for x > 0 with |error| < 2e-5 rad, branch-free so that the cloud pass vectorizes: bins
// are >= 1.7e-4 rad wide, and std::atan2 per point would dominate the cloud path. For x <= 0 the
// result is meaningless (the caller masks those points out).
inline float fast_atan2_pos_x(float y, float x) {
  const float ay = std::fabs(y);
  const float r = std::min(ay, x) / std::max(ay, x);  // in [0, 1]
  const float r2 = r * r;
  const float a =
      r *
      (0.99997726F +
       r2 * (-0.33262347F +
             r2 * (0.19354346F + r2 * (-0.11643287F + r2 * (0.05265332F + r2 * -0.01172120F)))));
  // Selects of constants only: a conditional FP operation would stop the vectorizer.
  const bool swap = ay > x;
  const float offset = swap ? std::numbers::pi_v<float> / 2 : 0.0F;
  const float sign = swap ? -1.0F : 1.0F;
  return std::copysign(offset + sign * a, y);
}

// Depth units [lo, hi] whose height cam_z + d * scale * ray_z lies in [lo_m, hi_m] on a row
// (empty: lo > hi): the band and drop tests of the depth path become integer ranges of d.
std::pair<std::uint16_t, std::uint16_t> units_with_height(float scale, float ray_z,
                                                          float camera_z_m, double lo_m,
                                                          double hi_m) {
  const double k = double{scale} * double{ray_z}, c = double{camera_z_m};
  const std::pair<std::uint16_t, std::uint16_t> empty{65535, 0};
  if (k == 0.0)
    return (lo_m <= c && c <= hi_m) ? std::pair<std::uint16_t, std::uint16_t>{1, 65535} : empty;
  double a = (lo_m - c) / k, b = (hi_m - c) / k;
  if (k < 0.0) std::swap(a, b);
  const double lo = std::max(1.0, std::ceil(a)), hi = std::min(65535.0, std::floor(b));
  if (!(lo <= hi)) return empty;
  return {static_cast<std::uint16_t>(lo), static_cast<std::uint16_t>(hi)};
}

// De-interleaves packed xyz points four at a time with vector shuffles (GCC vector extensions,
// any target; other compilers take the plain loop): for stride 3 the compiler's own version moves
// one float at a time and took about a seventh of the cloud path. Returns how many points it did.
#if defined(__GNUC__) && !defined(__clang__)
using Float4 = float __attribute__((vector_size(16)));
using Int4 = std::int32_t __attribute__((vector_size(16)));
#endif
inline std::size_t deinterleave_xyz(const float* __restrict p, std::size_t m, float* __restrict px,
                                    float* __restrict py, float* __restrict pz) {
#if defined(__GNUC__) && !defined(__clang__)
  const std::size_t n = m / 4 * 4;
  for (std::size_t j = 0; j < n; j += 4) {
    Float4 a, b, c;  // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
    std::memcpy(&a, p + 3 * j, sizeof a);
    std::memcpy(&b, p + 3 * j + 4, sizeof b);
    std::memcpy(&c, p + 3 * j + 8, sizeof c);
    // Each shuffle takes two lanes from each operand (one SSE shufps, or two NEON ops).
    const Float4 u = __builtin_shuffle(b, c, Int4{2, 3, 5, 6});  // x2 y2 x3 y3
    const Float4 v = __builtin_shuffle(a, b, Int4{1, 2, 4, 5});  // y0 z0 y1 z1
    const Float4 x = __builtin_shuffle(a, u, Int4{0, 3, 4, 6});
    const Float4 y = __builtin_shuffle(v, u, Int4{0, 2, 5, 7});
    const Float4 z = __builtin_shuffle(v, c, Int4{1, 3, 4, 7});
    std::memcpy(px + j, &x, sizeof x);
    std::memcpy(py + j, &y, sizeof y);
    std::memcpy(pz + j, &z, sizeof z);
  }
  return n;
#else
  (void)p, (void)m, (void)px, (void)py, (void)pz;
  return 0;
#endif
}

// Pass 1 of the cloud path for one chunk of m points: steps 1 and 2 and the bearing bin (left in
// `bin` as the bits of an int32 index, no_bin = invalid or outside the view). A plain function with
// restrict pointers and a compile-time stride for the common layouts (xyz, and xyz + pad as PCL's
// PointXYZ), so that the compiler vectorizes it, the division of the atan included. Finiteness is
// tested on the bits: a float comparison with a NaN here stops the vectorizer.
struct CloudPass {
  float r1, r2, r3, r7, r8;  // optical -> camera-ground rotation entries (no roll)
  float bearing_min_rad, inv_resolution, bins, camera_z_m;
  float range_limit2_m2, band_min_m, band_max_m, drop_z_m;
  std::int32_t no_bin;  // the bin count: a spare "seen" slot that nothing reads

  // `soa` is scratch for 3 * m floats: the points are first de-interleaved, so that the main
  // loop runs on full-width vectors.
  template <std::size_t kStride>
  void run(const float* __restrict p, std::size_t stride, std::size_t m, float* __restrict soa,
           float* __restrict xs, float* __restrict ys, float* __restrict zs, float* __restrict bin,
           float* __restrict key, std::uint32_t& in_range_out,
           std::uint32_t& below_ground_out) const {
    if constexpr (kStride != 0) stride = kStride;
    float* __restrict px = soa;
    float* __restrict py = soa + m;
    float* __restrict pz = soa + 2 * m;
    std::size_t j0 = 0;
    if constexpr (kStride == 3) j0 = deinterleave_xyz(p, m, px, py, pz);
    for (std::size_t j = j0; j < m; ++j) {
      px[j] = p[j * stride];
      py[j] = p[j * stride + 1];
      pz[j] = p[j * stride + 2];
    }
    constexpr std::uint32_t kExponent = 0x7f800000U;
    std::uint32_t in_range = 0, below_ground = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const float xo = px[j], yo = py[j], zo = pz[j];
      // Step 1: NaN/inf (all exponent bits set) or all-zero (librealsense's "no return").
      const auto bx = std::bit_cast<std::uint32_t>(xo), by = std::bit_cast<std::uint32_t>(yo),
                 bz = std::bit_cast<std::uint32_t>(zo);
      const bool finite = ((bx & kExponent) != kExponent) & ((by & kExponent) != kExponent) &
                          ((bz & kExponent) != kExponent);
      const bool nonzero = ((bx | by | bz) & 0x7fffffffU) != 0U;
      const float x = r1 * yo + r2 * zo;  // step 2
      const float y = r3 * xo;
      xs[j] = x;
      ys[j] = y;
      const float z = camera_z_m + r7 * yo + r8 * zo;
      zs[j] = z;
      // Behind the camera (x <= 0) or outside the bins: outside the field of view. The bin stays
      // a float here (a float-to-int conversion would stop the vectorizer).
      const float k = (fast_atan2_pos_x(y, x) - bearing_min_rad) * inv_resolution;
      const bool in_view = finite & nonzero & (x > 1e-6F) & (k >= 0.0F) & (k < bins);
      bin[j] = in_view ? k : -1.0F;
    }
    // Steps 4 and 5 in their own loop so that both loops vectorize.
    for (std::size_t j = 0; j < m; ++j) {
      const bool in_view = bin[j] >= 0.0F;
      const float x = xs[j], y = ys[j], z = zs[j];
      const float range2 = x * x + y * y;
      const bool ok = in_view & (range2 <= range_limit2_m2);
      const bool obstacle = ok & (z >= band_min_m) & (z <= band_max_m);
      in_range += ok ? 1U : 0U;
      below_ground += (in_view & (z < drop_z_m)) ? 1U : 0U;
      key[j] = obstacle ? range2 : kInf;
      // From here on the slot holds the bin index (no_bin outside the view): pass 2 then needs
      // neither a conversion nor a branch to mark the bin seen.
      const auto index = static_cast<std::int32_t>(bin[j]);
      bin[j] = std::bit_cast<float>(in_view ? index : no_bin);
    }
    in_range_out = in_range;
    below_ground_out = below_ground;
  }
};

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
  ray_y_col_.resize(w);
  ray_x_row_.resize(h);
  ray_z_row_.resize(h);
  for (std::size_t u = 0; u < w; ++u) {
    ray_y_col_[u] = static_cast<float>(rot_[3] * (static_cast<double>(u) - in.cx_px) / in.fx_px);
  }
  for (std::size_t v = 0; v < h; ++v) {
    const double yo = (static_cast<double>(v) - in.cy_px) / in.fy_px;
    ray_x_row_[v] = static_cast<float>(rot_[1] * yo + rot_[2]);
    ray_z_row_[v] = static_cast<float>(rot_[7] * yo + rot_[8]);
  }
  // Bearing of pixel (u, v) = atan2(ray_y_col_[u], ray_x_row_[v]): monotonic along a row, so
  // the extremes of the image are at its first and last columns.
  const auto pixel_bearing = [&](std::size_t u, std::size_t v) {
    return std::atan2(double{ray_y_col_[u]}, double{ray_x_row_[v]});
  };
  double bmin = std::numeric_limits<double>::infinity(), bmax = -bmin;
  for (std::size_t v = 0; v < h; ++v) {
    // A ray pointing backwards never reaches the ground ahead (the same test as update()).
    if (!(ray_x_row_[v] > 1e-6F)) continue;
    for (const std::size_t u : {std::size_t{0}, w - 1}) {
      bmin = std::min(bmin, pixel_bearing(u, v));
      bmax = std::max(bmax, pixel_bearing(u, v));
    }
  }
  if (!(bmax > bmin)) fail("camera.intrinsics give no field of view ahead");
  const double res = config_.bearing_resolution_rad;
  bin_count_ = static_cast<std::size_t>(std::ceil((bmax - bmin) / res));
  if (bin_count_ >= kNoBin) fail("too many bearing bins: raise perception.bearing_resolution_rad");
  bearing_rel_min_rad_ = 0.5 * (bmin + bmax) - 0.5 * static_cast<double>(bin_count_) * res;
  // Bins per column: along a column the bearing changes slowly (only through the row's
  // horizontal ray component), so each column keeps one bin for runs of rows. Store the bin of
  // every column at the first row that looks ahead, then per row the columns whose bin changes.
  first_row_ = h;
  col_first_bin_.assign(w, 0);
  change_offsets_.assign(h + 1, 0);
  change_col_.clear();
  change_bin_.clear();
  std::vector<std::uint16_t> current(w, kNoBin);
  for (std::size_t v = 0; v < h; ++v) {
    change_offsets_[v] = static_cast<std::uint32_t>(change_col_.size());
    if (!(ray_x_row_[v] > 1e-6F)) continue;
    for (std::size_t u = 0; u < w; ++u) {
      const auto b = static_cast<std::uint16_t>(bin_of_relative_bearing(pixel_bearing(u, v)));
      if (first_row_ == h) {
        col_first_bin_[u] = b;
      } else if (b != current[u]) {
        change_col_.push_back(static_cast<std::uint16_t>(u));
        change_bin_.push_back(b);
      }
      current[u] = b;
    }
    if (first_row_ == h) first_row_ = v;
  }
  change_offsets_[h] = static_cast<std::uint32_t>(change_col_.size());
  // The row of a column's nearest return is packed into the low bits of its squared range (see
  // update(DepthImageView)); with 480 rows that is 9 of the 23 mantissa bits.
  row_bits_ = 1;
  while ((std::size_t{1} << row_bits_) < h) ++row_bits_;
  col_key_.assign(w, 0.0F);
  col_seen_.assign(w, 0);
  col_bin_.assign(w, 0);

  bins_.resize(bin_count_);
  bin_seen_.assign(bin_count_ + 1, 0);  // + the cloud path's spare slot (see CloudPass)
  const std::size_t scratch = std::max(w, kCloudChunk);
  {
    // Region i starts 64-byte aligned at i * (its 4 KiB-rounded size + 576 B): distinct offsets
    // modulo 4 KiB, so that loads and stores of the arrays never alias in the L1 cache.
    constexpr std::size_t kLine = 16;   // floats per 64-byte cache line
    constexpr std::size_t kSkew = 144;  // 576 bytes
    const std::size_t region = (std::max(scratch, 3 * kCloudChunk) + 1023) / 1024 * 1024 + kSkew;
    scratch_arena_.assign(6 * region + kLine, 0.0F);
    const auto base = reinterpret_cast<std::uintptr_t>(scratch_arena_.data());
    float* p = scratch_arena_.data() + ((64 - base % 64) % 64) / sizeof(float);
    scratch_x_ = p;
    scratch_y_ = p + region;
    scratch_z_ = p + 2 * region;
    scratch_bin_ = p + 3 * region;
    scratch_key_ = p + 4 * region;
    scratch_soa_ = p + 5 * region;
  }
  scan_.points.reserve(bin_count_);
  scan_.obstacles.reserve(bin_count_);
  scan_.negative_obstacles.reserve(bin_count_);
  // Per bin, how far "nothing seen" means free: the farthest range at which the image shows the
  // bottom of the height band (an obstacle just taller than the clearance would have been seen
  // there), up to the range limit. At the image's bottom corners the pitched camera sees the
  // floor at wider bearings than anything higher: those bins are observed, yet a wall there is
  // out of the image a little above its foot, so they are free only as near as the band's
  // bottom is in view. A bin that shows the band's bottom only beyond the range limit (a level
  // camera mounted high) has no free range at all.
  bin_floor_range_m_.assign(bin_count_, 0.0);
  std::vector<double> nearest(bin_count_, std::numeric_limits<double>::infinity());
  const double drop_m = camera_height_m_ - band_min_m_;  // from the optical centre down to it
  for (std::size_t v = 0; v < h && drop_m > 0.0; ++v) {
    if (!(ray_x_row_[v] > 1e-6F) || !(ray_z_row_[v] < -1e-6F)) continue;  // not looking down
    const double t = drop_m / -double{ray_z_row_[v]};
    for (std::size_t u = 0; u < w; ++u) {
      const double range = t * std::hypot(double{ray_x_row_[v]}, double{ray_y_col_[u]});
      const std::size_t k = bin_of_relative_bearing(pixel_bearing(u, v));
      bin_floor_range_m_[k] = std::max(bin_floor_range_m_[k], range);
      nearest[k] = std::min(nearest[k], range);
    }
  }
  for (std::size_t k = 0; k < bin_count_; ++k) {
    double& r = bin_floor_range_m_[k];
    r = nearest[k] <= config_.range_limit_m ? std::min(r, config_.range_limit_m) : 0.0;
  }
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
  if (in.width_px <= 0 || in.height_px <= 0 || in.width_px > kMaxDepthImageSidePx ||
      in.height_px > kMaxDepthImageSidePx) {
    fail(std::string(what) + " size " + std::to_string(in.width_px) + " x " +
         std::to_string(in.height_px) + " px is not in [1, 4096]");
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
    b = BinAccumulator{kInf, 0.0F, 0.0F, 0U, kInf, 0.0F, 0.0F};
  }
  std::fill(bin_seen_.begin(), bin_seen_.end(), std::uint8_t{0});
  scan_.input_points = input_points;
  scan_.valid_points = 0;
}

// Steps 3-6 run in two stages per image row (depth) or chunk of points (cloud): branch-free loops
// that the compiler vectorizes (transform, range, band: the key is the squared range of an
// obstacle return), then the merge into the bearing bins below. The kernel holds the frame's
// constants as locals so that they stay in registers across the bin stores.
struct Perception::FrameKernel {
  BinAccumulator* bins;
  std::uint8_t* seen;
  float camera_z_m, range_limit_m, range_limit2_m2, band_min_m, band_max_m, drop_z_m;
  std::size_t valid = 0;

  explicit FrameKernel(Perception& p)
      : bins(p.bins_.data()),
        seen(p.bin_seen_.data()),
        camera_z_m(static_cast<float>(p.camera_height_m_)),
        range_limit_m(static_cast<float>(p.config_.range_limit_m)),
        range_limit2_m2(range_limit_m * range_limit_m),
        band_min_m(static_cast<float>(p.band_min_m_)),
        band_max_m(static_cast<float>(p.band_max_m_)),
        drop_z_m(-static_cast<float>(p.config_.negative_obstacle_depth_m)) {}

  // Pass 2: any valid return marks the bin looked at (step 3: blind is not free) ...
  void mark_seen(std::size_t bin) const { seen[bin] = 1U; }
  // ... and the nearest obstacle return per bin is kept (step 6).
  void merge(std::size_t bin, float key_m2, float x, float y) const {
    BinAccumulator& b = bins[bin];
    if (key_m2 < b.nearest_range2_m2) {
      b.nearest_range2_m2 = key_m2;
      b.nearest_x_rel_m = x;
      b.nearest_y_rel_m = y;
    }
  }

  // Step 4 (rare rows only): the ray went below the ground; it crossed z = 0 at the fraction f
  // of the way, and there the floor is missing.
  void add_drop(std::size_t bin, float x, float y, float z) const {
    if (!(z < drop_z_m)) return;
    const float f = camera_z_m / (camera_z_m - z);
    const float cross_range = f * std::sqrt(x * x + y * y);
    if (cross_range > range_limit_m) return;
    BinAccumulator& b = bins[bin];
    ++b.drop_returns;
    if (cross_range < b.drop_range_m) {
      b.drop_range_m = cross_range;
      b.drop_x_rel_m = f * x;
      b.drop_y_rel_m = f * y;
    }
  }
};

void Perception::check_depth_image(const DepthImageView& depth) const {
  const CameraIntrinsics& in = camera_.intrinsics;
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
}

const Scan& Perception::update(const DepthImageView& depth) {
  if (depth.width_px == 0 && depth.height_px == 0) {  // no pixels at all: blind, not an error
    begin_frame(0);
    finish_frame();
    return scan_;
  }
  check_depth_image(depth);
  const std::size_t w = static_cast<std::size_t>(depth.width_px);
  const std::size_t stride = depth.row_stride_px == 0 ? w : depth.row_stride_px;

  const std::size_t h = static_cast<std::size_t>(depth.height_px);
  begin_frame(w * h);
  const auto scale = static_cast<float>(depth.depth_scale_m);
  FrameKernel kernel(*this);
  const float* ray_y = ray_y_col_.data();
  // Per column, over the current run of rows with one bin: the smallest packed key (the squared
  // range of an obstacle return, or kNoObstacleKey, with the row in the low bits: comparing
  // packed keys compares ranges, and the winner's row comes back out) and whether any return was
  // seen. A column is flushed into its bin when its bin changes and at the end, so the per-pixel
  // work is a vectorized min/or, with no scatter into the bins.
  const std::uint32_t row_mask = (std::uint32_t{1} << row_bits_) - 1U;
  const float no_key =
      std::bit_cast<float>(std::bit_cast<std::uint32_t>(kNoObstacleKey) & ~row_mask);
  float* col_key = col_key_.data();
  std::uint16_t* col_seen = col_seen_.data();
  std::uint16_t* col_bin = col_bin_.data();
  std::fill(col_key_.begin(), col_key_.end(), no_key);
  std::fill(col_seen_.begin(), col_seen_.end(), std::uint16_t{0});
  std::copy(col_first_bin_.begin(), col_first_bin_.end(), col_bin_.begin());
  const auto flush = [&](std::size_t u) {
    const std::size_t bin = col_bin[u];
    if (col_seen[u] != 0) kernel.mark_seen(bin);
    if (col_key[u] < no_key) {
      const std::size_t v = std::bit_cast<std::uint32_t>(col_key[u]) & row_mask;
      const float z_o = static_cast<float>(depth.data[v * stride + u]) * scale;
      const float x = z_o * ray_x_row_[v], y = z_o * ray_y[u];
      kernel.merge(bin, x * x + y * y, x, y);
    }
    col_key[u] = no_key;
    col_seen[u] = 0;
  };
  // Per row the height of a return is linear in its depth units d (cam_z + d * scale * ray_z),
  // so the band and drop tests are integer ranges of d, and the squared horizontal range is
  // d^2 * (scale^2 ray_x^2 + scale^2 ray_y^2) with the column part precomputed per frame.
  float* range2_per_unit2_col = scratch_x_;
  for (std::size_t u = 0; u < w; ++u) {
    range2_per_unit2_col[u] = scale * scale * ray_y[u] * ray_y[u];
  }
  const float range_limit2 = kernel.range_limit2_m2;
  for (std::size_t v = first_row_; v < h; ++v) {
    const float ray_x = ray_x_row_[v], ray_z = ray_z_row_[v];
    if (!(ray_x > 1e-6F)) continue;  // the whole row looks backwards: no pixel reaches ahead
    for (std::uint32_t i = change_offsets_[v]; i < change_offsets_[v + 1]; ++i) {
      flush(change_col_[i]);
      col_bin[change_col_[i]] = change_bin_[i];
    }
    const std::uint16_t* row = depth.data + v * stride;
    const auto row_index = static_cast<std::uint32_t>(v);
    const auto [band_lo, band_hi] =
        units_with_height(scale, ray_z, kernel.camera_z_m, band_min_m_, band_max_m_);
    // Step 4's cue: more than negative_obstacle_depth_m below the ground.
    const auto [drop_lo, drop_hi] =
        units_with_height(scale, ray_z, kernel.camera_z_m, -1e30, double{kernel.drop_z_m} - 1e-9);
    const float row_part = scale * scale * ray_x * ray_x;
    std::uint32_t in_range = 0, below_ground = 0;
    for (std::size_t u = 0; u < w; ++u) {  // vectorized
      const std::uint16_t d = row[u];
      const bool valid = d != 0;  // step 1: d = 0 is no return
      const float df = static_cast<float>(d);
      const float range2 = df * df * (row_part + range2_per_unit2_col[u]);
      const bool ok = valid & (range2 <= range_limit2);            // step 5: range
      const bool obstacle = ok & (d >= band_lo) & (d <= band_hi);  // step 5: band
      in_range += ok ? 1U : 0U;
      below_ground += (valid & (d >= drop_lo) & (d <= drop_hi)) ? 1U : 0U;
      const float key = obstacle ? range2 : kNoObstacleKey;
      const float packed =
          std::bit_cast<float>((std::bit_cast<std::uint32_t>(key) & ~row_mask) | row_index);
      col_key[u] = std::min(col_key[u], packed);
      col_seen[u] = static_cast<std::uint16_t>(col_seen[u] | (valid ? 1U : 0U));
    }
    kernel.valid += in_range;
    if (below_ground > 0) {  // rare: a drop or stairs down in view (step 4)
      for (std::size_t u = 0; u < w; ++u) {
        if (row[u] == 0) continue;
        const float z_o = static_cast<float>(row[u]) * scale;
        kernel.add_drop(col_bin[u], z_o * ray_x, z_o * ray_y[u], kernel.camera_z_m + z_o * ray_z);
      }
    }
  }
  for (std::size_t u = 0; u < w; ++u) flush(u);
  scan_.valid_points = kernel.valid;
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
  const auto bmin = static_cast<float>(bearing_rel_min_rad_);
  const auto inv_res = static_cast<float>(1.0 / config_.bearing_resolution_rad);
  const auto nbins = static_cast<float>(bin_count_);
  // rot_ has zeros where roll would enter: x_g = r1 y + r2 z, y_g = r3 x, z_g = r7 y + r8 z.
  const auto r1 = static_cast<float>(rot_[1]), r2 = static_cast<float>(rot_[2]);
  const auto r3 = static_cast<float>(rot_[3]);
  const auto r7 = static_cast<float>(rot_[7]), r8 = static_cast<float>(rot_[8]);
  FrameKernel kernel(*this);
  float* xs = scratch_x_;
  float* ys = scratch_y_;
  float* zs = scratch_z_;
  float* bins = scratch_bin_;
  float* soa = scratch_soa_;
  const CloudPass pass{r1,
                       r2,
                       r3,
                       r7,
                       r8,
                       bmin,
                       inv_res,
                       nbins,
                       kernel.camera_z_m,
                       kernel.range_limit2_m2,
                       kernel.band_min_m,
                       kernel.band_max_m,
                       kernel.drop_z_m,
                       static_cast<std::int32_t>(bin_count_)};
  float* key = scratch_key_;
  const std::size_t stride = cloud.stride_floats;
  for (std::size_t start = 0; start < cloud.point_count; start += kCloudChunk) {
    const std::size_t m = std::min(kCloudChunk, cloud.point_count - start);
    const float* p = cloud.data + start * stride;
    std::uint32_t in_range = 0, below_ground = 0;
    if (stride == 3) {
      pass.run<3>(p, stride, m, soa, xs, ys, zs, bins, key, in_range, below_ground);
    } else if (stride == 4) {
      pass.run<4>(p, stride, m, soa, xs, ys, zs, bins, key, in_range, below_ground);
    } else {
      pass.run<0>(p, stride, m, soa, xs, ys, zs, bins, key, in_range, below_ground);
    }
    for (std::size_t j = 0; j < m; ++j) {  // pass 2
      const std::size_t bin = std::bit_cast<std::uint32_t>(bins[j]);
      kernel.mark_seen(bin);  // the spare slot outside the view
      if (key[j] < kInf) kernel.merge(bin, key[j], xs[j], ys[j]);  // only in view
    }
    if (below_ground > 0) {  // rare: a drop or stairs down in view (step 4)
      for (std::size_t j = 0; j < m; ++j) {
        const std::size_t bin = std::bit_cast<std::uint32_t>(bins[j]);
        if (bin < bin_count_) kernel.add_drop(bin, xs[j], ys[j], zs[j]);
      }
    }
    kernel.valid += in_range;
  }
  scan_.valid_points = kernel.valid;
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
    scan_.free_space.observed[k] = bin_seen_[k] != 0U;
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
      scan_.free_space.range_m[k] = bin_floor_range_m_[k];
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

// Stage 1, perception: one camera frame -> the local free space Q^V_t (paper Algorithm 1,
// Line 3; SPEC "The exploration loop" 1). Plain data in (a depth image or an xyz cloud in the
// camera optical frame), plain data out (Scan, on the ground plane in base_link).
//
// Per frame, in one pass over the pixels/points:
//  1. drop invalid returns (0, NaN, inf, all-zero xyz);
//  2. transform to base_link with the camera extrinsics (optical frame: z forward, x right,
//     y down; base_link: x forward, y left, z up, on the ground);
//  3. a valid return marks its bearing bin observed (blind is not free);
//  4. a return more than negative_obstacle_depth_m below the ground plane is a "floor missing"
//     cue: its ray crossed z = 0 where there is no floor (negative obstacle);
//  5. drop returns farther than range_limit_m (horizontal) and outside the height band
//     [robot.clearance_m, robot.height_m + height_margin_m];
//  6. project to the ground plane and keep the nearest return per bearing bin: the points come
//     out ordered by bearing without a sort.
// Then, over the bins (a few hundred): merge the negative-obstacle edges in as points, cluster
// consecutive points closer than cluster_epsilon_m into obstacles O_i with their vertices
// (angular extremes + nearest), fill the free-space profile, V_t and the nearest obstacle ahead.
//
// Bearings are measured at the camera's ground position (extrinsics x, y) from the base_link x
// axis, positive to the left, not wrapped (camera yaw +- half the field of view).
//
// Allocation: every buffer is sized in the constructor; update() allocates nothing.
// Errors: malformed input (null data, sizes that do not match, stride < width, non-finite or
// non-positive intrinsics, bad depth scale) throws std::invalid_argument saying what is wrong.
// An empty or all-invalid frame is not an error: it gives valid_points == 0 and every bin
// unobserved (the planner treats that as blind and stops).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/robot_config.hpp"
#include "perception/perception_config.hpp"
#include "perception/scan.hpp"
#include "perception/sensor_frame.hpp"

namespace rb5 {

class Perception {
 public:
  /// Validates all three (std::invalid_argument naming the bad value) and sizes every buffer.
  /// Depth images passed to update() must have exactly `camera.intrinsics`.
  Perception(const PerceptionConfig& config, const CameraConfig& camera, const RobotConfig& robot);
  // The scratch pointers point into this object's own arena: moves keep it, copies would not.
  Perception(const Perception&) = delete;
  Perception& operator=(const Perception&) = delete;
  Perception(Perception&&) noexcept = default;
  Perception& operator=(Perception&&) noexcept = default;

  /// One D435-style depth frame. Its intrinsics must equal the configured camera's.
  const Scan& update(const DepthImageView& depth);
  /// One xyz cloud in the camera optical frame [m] (organized or not; order does not matter).
  const Scan& update(const PointCloudView& cloud);

  /// The last result (empty before the first update()).
  const Scan& scan() const { return scan_; }
  const PerceptionConfig& config() const { return config_; }
  /// Height band [m above ground in base_link]: obstacles are returns with z in [min, max].
  double band_min_height_m() const { return band_min_m_; }
  double band_max_height_m() const { return band_max_m_; }
  /// Number of bearing bins (== scan().free_space.size()).
  std::size_t bin_count() const { return bin_count_; }

 private:
  // Per bearing bin, in the camera-ground frame (origin on the ground under the optical centre,
  // x = horizontal camera heading, z up) [m].
  struct BinAccumulator {
    float nearest_range2_m2;  // squared horizontal range of the nearest in-band return
    float nearest_x_rel_m;    // its ground position
    float nearest_y_rel_m;
    std::uint32_t drop_returns;  // returns below the ground by more than the threshold
    float drop_range_m;          // nearest ground crossing of such a return's ray
    float drop_x_rel_m, drop_y_rel_m;
  };
  struct FrameKernel;  // the per-point work, with the frame's constants in registers

  void begin_frame(std::size_t input_points);
  void finish_frame();
  std::size_t bin_of_relative_bearing(double bearing_rel_rad) const;
  void check_intrinsics(const CameraIntrinsics& intrinsics, const char* what) const;
  /// Throws naming what is wrong when a depth image cannot be this camera's.
  void check_depth_image(const DepthImageView& depth) const;

  PerceptionConfig config_;
  CameraConfig camera_;
  RobotConfig robot_;
  double band_min_m_ = 0.0;
  double band_max_m_ = 0.0;

  // Rotation optical -> camera-ground axes (row-major), camera height above ground.
  double rot_[9] = {};
  double camera_height_m_ = 0.0;
  double bearing_rel_min_rad_ = 0.0;  // bin 0's lower edge, relative to the camera yaw
  std::size_t bin_count_ = 0;

  // Depth path look-up tables. Without roll, the camera-ground ray of pixel (u, v) for
  // z_optical = 1 is (ray_x_row_[v], ray_y_col_[u], ray_z_row_[v]); its bearing does not depend
  // on the depth. Bins per column: col_first_bin_ at first_row_, then per row v the columns
  // change_col_[i] whose bin becomes change_bin_[i], i in [change_offsets_[v], [v + 1]).
  std::vector<float> ray_y_col_;
  std::vector<float> ray_x_row_;
  std::vector<float> ray_z_row_;
  std::size_t first_row_ = 0;
  std::vector<std::uint16_t> col_first_bin_;
  std::vector<std::uint32_t> change_offsets_;
  std::vector<std::uint16_t> change_col_, change_bin_;
  int row_bits_ = 1;
  // Per-frame column accumulators (see update(DepthImageView)).
  std::vector<float> col_key_;
  std::vector<std::uint16_t> col_seen_, col_bin_;

  std::vector<BinAccumulator> bins_;
  // Observed bins: any valid return in the bin (a store, not a count: no dependency chain).
  std::vector<std::uint8_t> bin_seen_;
  // Pass-1 results of one image row or cloud chunk (see FrameKernel).
  // One arena, each array 64-byte aligned and at its own offset modulo 4 KiB (see the
  // constructor): the hot loops' speed then does not depend on where the heap put them.
  std::vector<float> scratch_arena_;
  float* scratch_x_ = nullptr;
  float* scratch_y_ = nullptr;
  float* scratch_z_ = nullptr;
  float* scratch_bin_ = nullptr;  // bearing bin as a float, -1 = outside the view
  float* scratch_key_ = nullptr;  // squared range of an obstacle point, +inf otherwise
  float* scratch_soa_ = nullptr;  // the chunk's x, y, z de-interleaved
  Scan scan_;
  // Per bin, the free range when nothing was seen there (see FreeSpaceProfile) [m].
  std::vector<double> bin_floor_range_m_;
};

}  // namespace rb5

// A simulated Intel RealSense D435 depth stream (SPEC "The robot": 640 x 480, 87 x 58 deg,
// pinhole, min range 0.3 m, invalid = 0, depth RMS error growing with the square of the distance,
// random dropouts), mounted on base_link by CameraExtrinsics, looking at a HeightGrid (walls and
// obstacles are vertical prisms with flat tops, the floor is z = 0).
//
// 2.5D rendering: once per frame, one 2D ray per bearing bin is cast through the grid from the
// camera's ground position, collecting the runs of cells with the same height (range in, range
// out, height). Each pixel's ray has a fixed bearing bin, vertical slope and depth-per-metre
// (precomputed at construction); it takes the first run whose face or top it meets, else the
// floor. Depth is the optical-axis z (as the D435 reports it), quantised to depth_scale_m.
// render() allocates nothing.
//
// Speed (bench/sim, BM_DepthCameraFrame): the runs of all bins sit back to back in one small
// array (a few kB, in L1) instead of a fixed slot of kMaxRunsPerBin per bin (250 kB); the noise
// pass is vectorised (sim/depth_noise.hpp); the geometry pass is a row kernel
// (sim/depth_geometry.hpp). The image is bit for bit what the per-pixel formulas give.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "perception/sensor_frame.hpp"
#include "sim/depth_geometry.hpp"
#include "sim/height_grid.hpp"

namespace rb5::sim {

struct DepthNoiseConfig {
  /// sigma(z) = depth_rms_per_m2 * z^2 [1/m]: 0.0075 gives 3 cm = 1.5 % RMS at 2 m (D435: < 2 %).
  double depth_rms_per_m2 = 0.0075;
  /// Probability that a pixel with a return comes back invalid (0) anyway [-].
  double dropout_probability = 0.02;
  /// Returns beyond this range are invalid [m] (the D435 gives little past 6-10 m).
  double max_range_m = 10.0;
};

class DepthCamera {
 public:
  DepthCamera(const CameraConfig& camera, const DepthNoiseConfig& noise, std::uint64_t seed);

  /// Renders one frame of the grid seen from the robot at `pose_map` (true pose). The returned
  /// view points into this object's buffer, valid until the next render().
  DepthImageView render(const HeightGrid& grid, const Pose2& pose_map);

  /// Without noise or dropouts (for tests and the coverage truth).
  void set_noise_enabled(bool enabled) { noise_enabled_ = enabled; }

  /// The ground-truth horizontal range [m] at which each bearing bin's 2D ray met a cell at least
  /// `blocking_height_m` tall in the last render (or the cast limit), and the bins' bearings.
  std::size_t bin_count() const { return bin_count_; }
  double bin_bearing_base_rad(std::size_t bin) const;  ///< bearing in base_link at the camera
  double bin_block_range_m(std::size_t bin) const { return block_range_m_[bin]; }
  Vec2 camera_ground_map() const { return camera_ground_map_; }
  double camera_yaw_map_rad() const { return camera_yaw_map_rad_; }
  const CameraConfig& config() const { return camera_; }
  /// Runs at least this tall block the view for bin_block_range_m() (default: the clearance).
  void set_blocking_height(double height_m) { blocking_height_m_ = static_cast<float>(height_m); }
  const std::vector<std::uint16_t>& buffer() const { return depth_; }

 private:
  static constexpr std::size_t kMaxRunsPerBin = 24;

  void cast_bins(const HeightGrid& grid);

  CameraConfig camera_;
  DepthNoiseConfig noise_;
  bool noise_enabled_ = true;
  std::uint64_t noise_key_;            ///< from the seed: the noise's counter-based key
  std::uint64_t frame_count_ = 0;      ///< frames rendered (the noise counter's frame part)
  std::vector<float> gaussian_table_;  ///< normal quantiles, each of variance 1/2 (two per draw)
  // Per pixel, precomputed from intrinsics and extrinsics.
  std::vector<std::uint16_t> pixel_bin_;
  std::vector<float> pixel_slope_;        ///< dz / d(horizontal distance) of the pixel ray
  std::vector<float> pixel_depth_per_m_;  ///< optical z per metre of horizontal distance
  // Per bin.
  std::size_t bin_count_ = 0;
  double bin_min_rad_ = 0.0;  ///< bearing of bin 0's left edge, camera frame (x forward, y left)
  double bin_step_rad_ = 0.0;
  double max_slope_ = 0.0;
  std::vector<DepthRun> runs_;  ///< all bins' runs back to back (room for kMaxRunsPerBin each)
  std::vector<DepthBinCast> bin_cast_;  ///< one bin's runs are runs_[first, first + count)
  std::vector<double> block_range_m_;
  std::vector<std::uint16_t> depth_;
  std::vector<float> row_z_m_;  ///< one row's true depths before noise (0: no return)
  Vec2 camera_ground_map_ = Vec2::Zero();
  double camera_yaw_map_rad_ = 0.0;
  double camera_height_m_ = 0.0;
  float blocking_height_m_ = 0.19f;
};

}  // namespace rb5::sim
